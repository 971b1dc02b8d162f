#include "experiment/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/plot.hpp"
#include "dic/output.hpp"
#include "experiment/series.hpp"
#include "shpb/report.hpp"

namespace rocklab::experiment {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

core::InputError TimingError(const std::filesystem::path& config, const std::string& what,
                             const std::string& expected) {
  return core::InputError(
      core::Error{core::Location{config.string(), 0, 0, "trigger_offset"}, what, expected});
}

// The bars' histories at every frame's time.
struct Joined {
  std::vector<double> frame, time, stress, strain, strain_rate;
};

Joined Join(const dic::Sequence& sequence, const shpb::ReduceResult& bars) {
  const std::size_t nf = sequence.frames.size();
  Joined j{std::vector<double>(nf), sequence.times, std::vector<double>(nf),
           std::vector<double>(nf), std::vector<double>(nf)};
  for (std::size_t k = 0; k < nf; ++k) {
    j.frame[k] = static_cast<double>(k);
    j.stress[k] = Interpolate(bars.time, bars.stress, j.time[k]);
    j.strain[k] = Interpolate(bars.time, bars.strain, j.time[k]);
    j.strain_rate[k] = Interpolate(bars.time, bars.strain_rate, j.time[k]);
  }
  return j;
}

// Each DIC gauge's strain rate over the bars' strain-rate plateau before the crack (a least-
// squares slope) and frame by frame (central differences).
struct GaugeRates {
  nlohmann::json slope = nlohmann::json::object(), over_bars = nlohmann::json::object();
  std::vector<std::vector<double>> per_frame;
};

GaugeRates RatesOf(const dic::DicConfig& dic, const dic::TrackResult& track, const Joined& j,
                   const shpb::ReduceResult& bars, std::optional<int> onset,
                   std::vector<std::string>& notes) {
  GaugeRates out;
  const std::size_t nf = j.time.size();
  for (std::size_t g = 0; g < dic.gauge.size(); ++g) {
    const std::vector<double>& e = track.gauges[g];
    std::vector<double> rate(nf, kNan), tt, yy;
    for (std::size_t k = 1; k + 1 < nf; ++k)
      rate[k] = (e[k + 1] - e[k - 1]) / (j.time[k + 1] - j.time[k - 1]);
    for (std::size_t k = 0; k < nf; ++k) {
      const bool cracked = onset && static_cast<int>(k) >= *onset;
      if (!cracked && j.time[k] >= bars.plateau.start && j.time[k] <= bars.plateau.end &&
          std::isfinite(e[k])) {
        tt.push_back(j.time[k]);
        yy.push_back(e[k]);
      }
    }
    // Strains compare as magnitudes: a gauge reads extension positive, the bars compression.
    const double slope = Slope(tt, yy);
    const std::string& name = dic.gauge[g].name;
    out.slope[name] = std::isfinite(slope) ? nlohmann::json(slope) : nlohmann::json(nullptr);
    out.over_bars[name] = std::isfinite(slope) && bars.plateau.mean != 0
                              ? nlohmann::json(std::abs(slope) / bars.plateau.mean)
                              : nlohmann::json(nullptr);
    if (!std::isfinite(slope)) {
      notes.push_back(
          fmt::format("gauge {}: fewer than 3 frames before the crack in the strain-rate plateau, "
                      "no DIC strain rate",
                      name));
    }
    out.per_frame.push_back(std::move(rate));
  }
  return out;
}

void WriteJoined(const core::OutputFolder& out, const dic::DicConfig& dic,
                 const dic::TrackResult& track, const Joined& j, const GaugeRates& rates) {
  std::vector<core::CsvOutColumn> columns = {{"frame", j.frame},
                                             {"time_s", j.time},
                                             {"stress_Pa", j.stress},
                                             {"bar_strain", j.strain},
                                             {"bar_strain_rate_per_s", j.strain_rate}};
  for (std::size_t g = 0; g < dic.gauge.size(); ++g) {
    columns.push_back({"dic_" + dic.gauge[g].name, track.gauges[g]});
    columns.push_back({"dic_" + dic.gauge[g].name + "_rate_per_s", rates.per_frame[g]});
  }
  core::WriteCsv(out.File("experiment.csv"), columns);
}

nlohmann::json ResultsOf(const PreparedExperiment& p, const shpb::ReduceResult& bars,
                         std::optional<int> onset, const GaugeRates& rates) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  const std::vector<double>& t = p.sequence.times;
  const auto at = [&t](int k) { return t[static_cast<std::size_t>(k)]; };
  const int n = static_cast<int>(t.size());
  return {
      {"peak_stress_Pa", bars.peak_stress},
      {"time_of_peak_s", bars.time_of_peak},
      {"strain_at_peak", bars.strain_at_peak},
      {"strain_rate_plateau_per_s", bars.plateau.mean},
      {"equilibrium_ratio_at_peak", bars.equilibrium_ratio_at_peak},
      {"frames", n},
      {"frame_interval_s", 1.0 / p.config.frame_rate},
      {"first_frame_time_s", at(0)},
      {"last_frame_time_s", at(n - 1)},
      {"crack_onset_frame", onset ? nlohmann::json(*onset) : nlohmann::json(nullptr)},
      {"crack_onset_frame_time_s", onset ? nlohmann::json(at(*onset)) : nlohmann::json(nullptr)},
      {"crack_time_s", optional(bars.crack_time)},
      {"crack_onset_window_s",
       onset ? nlohmann::json({at(*onset - 1), at(*onset)}) : nlohmann::json(nullptr)},
      {"crack_damage_stress_Pa", optional(bars.crack_damage_stress)},
      {"crack_damage_ratio", optional(bars.crack_damage_ratio)},
      {"dic_strain_rate_per_s", rates.slope},
      {"dic_over_bar_strain_rate", rates.over_bars}};
}

// The report page: stress and strain rate against time with the frames and the crack onset;
// stress against the DIC strains (as the thesis plots the dynamic UCT) up to the first cracked
// frame (after it a gauge across the crack reads its opening); the strain field before and
// after the crack.
void WriteReport(const core::OutputFolder& out, const PreparedExperiment& p,
                 const shpb::ReduceResult& bars, const dic::TrackResult& track, const Joined& j,
                 std::optional<int> onset) {
  const bool disc = p.shpb.specimen.kind == shpb::SpecimenKind::kDisc;
  core::LinePlot history;
  history.title = "stress and strain rate on the gauge clock";
  history.x_label = "time (us)";
  history.y_label = disc ? "indirect tensile stress (MPa)" : "stress (MPa)";
  history.y2_label = "strain rate (1/s)";
  history.series = {
      core::Series("stress (bars)", core::Scaled(bars.time, 1e6), core::Scaled(bars.stress, 1e-6)),
      core::Series("strain rate (bars)", core::Scaled(bars.time, 1e6), bars.strain_rate,
                   core::SeriesStyle::kLines, true),
      core::Series("frames", core::Scaled(j.time, 1e6), core::Scaled(j.stress, 1e-6),
                   core::SeriesStyle::kPoints)};
  if (onset)
    history.markers.push_back(
        {1e6 * *bars.crack_time, fmt::format("crack (before frame {})", *onset)});
  const double span = j.time.back() - j.time.front();
  history.x_range =
      std::pair{1e6 * (j.time.front() - 0.05 * span), 1e6 * (j.time.back() + 0.05 * span)};
  core::WriteLinePlot(history, out.File("history.png"));

  const std::size_t shown = onset ? static_cast<std::size_t>(*onset) + 1 : j.time.size();
  core::LinePlot curves;
  curves.title = "stress against strain up to the crack";
  curves.x_label = "strain (-): DIC gauges extension positive, bars compression positive";
  curves.y_label = history.y_label;
  std::vector<double> bar_strain, bar_stress;
  for (std::size_t i = 0; i < bars.time.size() && bars.time[i] <= j.time[shown - 1]; ++i) {
    bar_strain.push_back(bars.strain[i]);
    bar_stress.push_back(1e-6 * bars.stress[i]);
  }
  curves.series.push_back(core::Series("bars", bar_strain, bar_stress));
  for (std::size_t g = 0; g < p.dic.gauge.size(); ++g) {
    std::vector<double> x, y;
    for (std::size_t k = 0; k < shown; ++k) {
      if (!std::isfinite(j.stress[k])) continue;
      x.push_back(track.gauges[g][k]);
      y.push_back(1e-6 * j.stress[k]);
    }
    curves.series.push_back(
        core::Series("DIC " + p.dic.gauge[g].name, x, y, core::SeriesStyle::kLinesPoints));
  }
  core::WriteLinePlot(curves, out.File("stress_strain.png"));

  const int n_frames = static_cast<int>(j.time.size());
  std::vector<std::filesystem::path> panels = {out.File("history.png"),
                                               out.File("stress_strain.png")};
  const auto overlay = [&](int k) {
    return out.File("dic") /
           fmt::format("{}_frame_{:04d}.png", core::EnumToString(p.dic.output.field), k);
  };
  if (onset && std::filesystem::exists(overlay(*onset - 1))) panels.push_back(overlay(*onset - 1));
  if (std::filesystem::exists(overlay(n_frames - 1))) panels.push_back(overlay(n_frames - 1));
  core::WritePage(fmt::format("rocklab experiment: {}", p.config_path.filename().string()), panels,
                  2, 800, out.File("report.png"));
}

}  // namespace

PreparedExperiment PrepareExperiment(const std::filesystem::path& config_path) {
  PreparedExperiment p;
  p.config_path = config_path;
  p.config = core::LoadConfig<ExperimentConfig>(config_path);
  p.shpb = core::LoadConfig<shpb::ShpbConfig>(p.config.shpb);
  p.shpb.crack.reset();
  p.dic = core::LoadConfig<dic::DicConfig>(p.config.dic);
  p.inputs = p.shpb.Inputs();
  for (const auto& f : p.dic.Inputs()) p.inputs.push_back(f);
  p.inputs.insert(p.inputs.end(), {config_path, p.config.shpb, p.config.dic});
  if (p.dic.images.frame_rate &&
      std::abs(*p.dic.images.frame_rate / p.config.frame_rate - 1) > 1e-9) {
    p.notes.push_back(
        fmt::format("the dic config's frame_rate {:.6g} is replaced by the experiment's {:.6g}",
                    *p.dic.images.frame_rate, p.config.frame_rate));
  }
  p.dic.images.frame_rate = p.config.frame_rate;
  p.dic.images.time_of_first_frame = p.config.trigger_offset;
  p.dic.roi.LoadMask();
  p.record = shpb::LoadRecord(p.shpb);
  p.sequence = dic::LoadSequence(p.dic.images);
  try {
    p.dic.CheckFrames(p.sequence.frames.front().width, p.sequence.frames.front().height,
                      p.sequence.frames.size());
  } catch (const core::InputError& e) {
    throw core::LocatedIn(e, p.config.dic);
  }
  // The bars first: their peak tells whether the frames can be on this clock.
  p.bars = shpb::Reduce(p.shpb, p.record);
  const double last = p.sequence.times.back();
  if (last < p.bars.time_of_peak) {
    throw TimingError(
        config_path,
        fmt::format("the {} frames end at {:.4g} us on the gauge clock, before the stress peak at "
                    "{:.4g} us: the frame "
                    "rate or the trigger offset cannot be right (or the camera stopped early)",
                    p.sequence.frames.size(), 1e6 * last, 1e6 * p.bars.time_of_peak),
        "frame_rate and trigger_offset that put the frames over the loading");
  }
  return p;
}

ExperimentOutcome RunExperiment(const PreparedExperiment& p, const core::OutputFolder& out,
                                core::Progress& progress) {
  ExperimentOutcome outcome{p.bars, {}, {}, p.notes};
  dic::TrackOutcome dic;
  {
    auto sub = core::OutputFolder::Begin(out.File("dic"), false);
    dic = dic::TrackAndWrite(p.dic, p.sequence, sub, progress);
    sub.Commit();
  }
  // The crack opened between the last frame without it and the first with it: its time is taken
  // as the middle of that interval (within half a frame interval of the truth).
  const std::optional<int> onset = dic.crack.onset_frame;
  shpb::ShpbConfig shpb_config = p.shpb;
  if (onset) {
    const auto at = [&p](int k) { return p.sequence.times[static_cast<std::size_t>(k)]; };
    const double t = 0.5 * (at(*onset - 1) + at(*onset));
    const double load = Interpolate(p.bars.time, p.bars.stress, t);
    if (!(load >= 0.05 * p.bars.peak_stress)) {
      throw TimingError(
          p.config_path,
          fmt::format(
              "the crack onset (before frame {}, {:.4g} us on the gauge clock) comes before the "
              "specimen is loaded "
              "(the stress there is {}): the frame rate or the trigger offset cannot be right",
              *onset, 1e6 * t,
              std::isfinite(load)
                  ? fmt::format("{:.2g} % of its peak", 100 * load / p.bars.peak_stress)
                  : std::string("outside the analysed window")),
          "frame_rate and trigger_offset that put the crack under load");
    }
    shpb_config.crack = shpb::CrackOptions{t};
    outcome.bars = shpb::Reduce(shpb_config, p.record);
  } else {
    outcome.notes.push_back("DIC found no crack: no crack-damage stress");
  }
  {
    auto sub = core::OutputFolder::Begin(out.File("shpb"), false);
    shpb::WriteReduction(sub, shpb_config, p.record, outcome.bars);
    sub.Commit();
  }
  const Joined joined = Join(p.sequence, outcome.bars);
  const GaugeRates rates = RatesOf(p.dic, dic.track, joined, outcome.bars, onset, outcome.notes);
  WriteJoined(out, p.dic, dic.track, joined, rates);
  outcome.crack_onset_frame = onset;
  outcome.results = ResultsOf(p, outcome.bars, onset, rates);
  outcome.notes.insert(outcome.notes.end(), outcome.bars.notes.begin(), outcome.bars.notes.end());
  outcome.results["notes"] = outcome.notes;
  core::WriteSummary(out, "experiment", outcome.results, core::ConfigToJson(p.config));
  WriteReport(out, p, outcome.bars, dic.track, joined, onset);
  return outcome;
}

}  // namespace rocklab::experiment
