#include "apps/experiment_command.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/dic_command.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output_folder.hpp"
#include "core/plot.hpp"
#include "dic/config.hpp"
#include "dic/sequence.hpp"
#include "dic/synth_config.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/report.hpp"
#include "shpb/virtual_bar.hpp"

namespace rocklab::apps {

void ExperimentConfig::Describe(core::Schema<ExperimentConfig>& s) {
  s.Field("shpb", &ExperimentConfig::shpb, "the `rocklab shpb reduce` config of the test (it names the gauge CSV)").Required();
  s.Field("dic", &ExperimentConfig::dic, "the `rocklab dic track` config of its frames (it names the frames and the DIC gauges)")
      .Required();
  s.Field("frame_rate", &ExperimentConfig::frame_rate, "frames per second of the camera (it replaces the dic config's)")
      .Unit("1/s")
      .Required()
      .Above(0);
  s.Field("trigger_offset", &ExperimentConfig::trigger_offset, "time of frame 0 on the gauge (recorder) clock").Unit("s").Required();
}

void ExperimentSynthConfig::Describe(core::Schema<ExperimentSynthConfig>& s) {
  s.Field("bar", &ExperimentSynthConfig::bar, "a `rocklab synth shpb` config: bars, striker, specimen and its law").Required();
  s.Field("speckle", &ExperimentSynthConfig::speckle,
          "a `rocklab synth speckle` config: camera, pattern, field kind (brazilian for a disc, strain for a cylinder), crack")
      .Required();
  s.Field("trigger_offset", &ExperimentSynthConfig::trigger_offset, "time of frame 0 on the gauge clock").Unit("s");
  s.Field("crack_stress_fraction", &ExperimentSynthConfig::crack_stress_fraction,
          "the crack opens when the specimen's stress first reaches this fraction of its peak")
      .Above(0)
      .Max(1);
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// y at x by linear interpolation in increasing xs; NaN outside [xs.front(), xs.back()].
double Interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty() || !(x >= xs.front()) || !(x <= xs.back())) return kNan;
  const auto it = std::lower_bound(xs.begin(), xs.end(), x);
  const std::size_t j = static_cast<std::size_t>(it - xs.begin());
  if (j == 0) return ys.front();
  const double f = (x - xs[j - 1]) / (xs[j] - xs[j - 1]);
  return ys[j - 1] + f * (ys[j] - ys[j - 1]);
}

core::InputError TimingError(const std::string& config, const std::string& key, const std::string& what, const std::string& expected) {
  return core::InputError(core::Error{core::Location{config, 0, 0, key}, what, expected});
}

// ---------------------------------------------------------------------------------------------
// rocklab synth experiment

void RunSynthExperiment(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<ExperimentSynthConfig>(args.config);
  const auto bar = core::LoadConfig<shpb::SynthConfig>(config.bar);
  auto speckle = core::LoadConfig<dic::SpeckleSynthConfig>(config.speckle);
  const bool disc = bar.specimen.kind == shpb::SpecimenKind::kDisc;
  const std::string field_kind = disc ? "brazilian" : "strain";
  if (speckle.field.kind != field_kind) {
    throw TimingError(config.speckle.string(), "field.kind",
                      fmt::format("field.kind = \"{}\" does not show a {} (the bar config's specimen)", speckle.field.kind,
                                  disc ? "disc" : "cylinder"),
                      fmt::format("field.kind = \"{}\"", field_kind));
  }
  if (!speckle.crack.enabled) {
    throw TimingError(config.speckle.string(), "crack.enabled", "a virtual experiment needs its crack", "crack.enabled = true");
  }
  const shpb::VirtualTest test = shpb::RunVirtualTest(bar);
  const nlohmann::json bar_truth = shpb::TruthSummary(test, bar);

  // The true histories on the specimen clock: the peak, and the crack when the stress first
  // reaches its fraction of the peak (interpolated between samples).
  const auto peak_it = std::max_element(test.stress.begin(), test.stress.end());
  const std::size_t ip = static_cast<std::size_t>(peak_it - test.stress.begin());
  const double peak = *peak_it, t_peak = test.face_time[ip];
  const double crack_stress = config.crack_stress_fraction * peak;
  std::size_t ic = 0;
  while (test.stress[ic] < crack_stress) ++ic;
  double t_crack = test.face_time[ic];
  if (ic > 0) {
    const double f = (crack_stress - test.stress[ic - 1]) / (test.stress[ic] - test.stress[ic - 1]);
    t_crack = test.face_time[ic - 1] + f * (test.face_time[ic] - test.face_time[ic - 1]);
  }

  const int frames = speckle.frames;
  const double rate = speckle.camera.frame_rate;
  const auto time_of = [&](int k) { return config.trigger_offset + k / rate; };
  if (time_of(frames - 1) < std::max(t_peak, t_crack)) {
    throw TimingError(args.config, "trigger_offset",
                      fmt::format("the {} frames at {:.6g} fps end at {:.4g} us, before the stress peak at {:.4g} us", frames, rate,
                                  1e6 * time_of(frames - 1), 1e6 * t_peak),
                      "more frames, or an earlier trigger_offset");
  }
  int onset = 0;
  while (time_of(onset) < t_crack) ++onset;
  if (onset < 1) {
    throw TimingError(args.config, "trigger_offset",
                      fmt::format("frame 0 at {:.4g} us comes after the crack at {:.4g} us", 1e6 * time_of(0), 1e6 * t_crack),
                      "a trigger_offset before the crack, so that frame 0 shows the specimen whole");
  }
  // The field follows the specimen: the disc's elastic field grows with its load (full size at
  // the peak stress, sigma_t / E at the centre); the cylinder's homogeneous strain is the
  // specimen's strain (full size at the strain of the peak, compression along y).
  std::vector<double> scale(static_cast<std::size_t>(frames)), opening(scale.size());
  const double strain_at_peak = test.strain[ip];
  if (disc) {
    speckle.field.tensile_strain = peak / bar.material.youngs_modulus;
  } else {
    speckle.field.strain = {speckle.field.poisson * strain_at_peak, -strain_at_peak, 0.0};
  }
  dic::CrackOptions crack = speckle.crack;
  crack.onset_frame = onset;
  for (int k = 0; k < frames; ++k) {
    const double t = time_of(k);
    const double s = disc ? Interpolate(test.face_time, test.stress, t) / peak : Interpolate(test.face_time, test.strain, t) / strain_at_peak;
    scale[static_cast<std::size_t>(k)] = std::isfinite(s) ? std::max(0.0, s) : (t < test.face_time.front() ? 0.0 : 1.0);
    opening[static_cast<std::size_t>(k)] = crack.OpeningAt(k, frames);
  }

  auto out = core::OutputFolder::Begin(args.out, context.force, {args.config, config.bar, config.speckle});
  {
    auto sub = core::OutputFolder::Begin(out.File("bar"), false);
    shpb::WriteVirtualTest(sub, bar, test);
    sub.Commit();
  }
  {
    auto sub = core::OutputFolder::Begin(out.File("camera"), false);
    RenderSpeckle(speckle, scale, opening, sub, false);
    // Virtual gauges as in the lab: across and along the loaded diameter of the disc (both off
    // the crack line by a tenth of the radius where they run along it), axial and lateral on
    // the cylinder.
    const auto [cx, cy] = speckle.Centre();
    const double r = disc ? speckle.field.radius : 0.4 * std::min(speckle.camera.width, speckle.camera.height);
    const auto gauge = [](const std::string& name, double x0, double y0, double x1, double y1) {
      return fmt::format("\n[[gauge]]\nname = \"{}\"\nkind = \"line\"\npoints = [[{:.1f}, {:.1f}], [{:.1f}, {:.1f}]]\n", name, x0, y0, x1, y1);
    };
    std::string gauges = disc ? gauge("horizontal", cx - 0.4 * r, cy, cx + 0.4 * r, cy) +
                                    gauge("vertical", cx + 0.1 * r, cy - 0.4 * r, cx + 0.1 * r, cy + 0.4 * r)
                              : gauge("axial", cx + 0.2 * r, cy - 0.6 * r, cx + 0.2 * r, cy + 0.6 * r) +
                                    gauge("lateral", cx - 0.6 * r, cy + 0.3 * r, cx + 0.6 * r, cy + 0.3 * r);
    core::WriteFileAtomic(sub.File("dic.toml"),
                          SpeckleTrackToml(speckle) + fmt::format("\n[output]\nfield = \"{}\"\n", disc ? "exx" : "eyy") + gauges);
    sub.Commit();
  }
  core::WriteFileAtomic(out.File("experiment.toml"),
                        fmt::format("# The virtual experiment written by `rocklab synth experiment {}`.\n"
                                    "# Run it: rocklab experiment experiment.toml --out DIR\n"
                                    "shpb = \"bar/shpb.toml\"\ndic = \"camera/dic.toml\"\nframe_rate = {:.17g}\ntrigger_offset = {:.17g}\n",
                                    std::filesystem::path(args.config).filename().string(), rate, config.trigger_offset));
  nlohmann::json truth = {{"specimen", disc ? "disc" : "cylinder"},
                          {"peak_stress_Pa", peak},
                          {"time_of_peak_s", t_peak},
                          {"strain_at_peak", strain_at_peak},
                          {"strain_rate_plateau_per_s", bar_truth["strain_rate_plateau_per_s"]},
                          {"crack_time_s", t_crack},
                          {"crack_damage_stress_Pa", crack_stress},
                          {"crack_damage_ratio", config.crack_stress_fraction},
                          {"crack_onset_frame", onset},
                          {"crack_onset_frame_time_s", time_of(onset)},
                          {"frames", frames},
                          {"frame_interval_s", 1.0 / rate},
                          {"first_frame_time_s", time_of(0)},
                          {"field_scale", scale},
                          {"crack_opening_px", opening}};
  core::WriteSummary(out, "synth experiment", truth, core::ConfigToJson(config));
  out.Commit();
  if (!context.quiet) {
    std::cout << fmt::format("virtual experiment: peak {:.4g} MPa at {:.4g} us, crack at {:.4g} us ({:.4g} MPa), first in frame {} of {}\n",
                             1e-6 * peak, 1e6 * t_peak, 1e6 * t_crack, 1e-6 * crack_stress, onset, frames);
    std::cout << "run it with: rocklab experiment " << (out.final_path() / "experiment.toml").string() << " --out DIR\n";
  }
}

// ---------------------------------------------------------------------------------------------
// rocklab experiment

// The slope of least squares y = a + b t over the points (at least 3, else NaN).
double Slope(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  if (n < 3) return kNan;
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mt += t[i], my += y[i];
  mt /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sty = 0, stt = 0;
  for (std::size_t i = 0; i < n; ++i) sty += (t[i] - mt) * (y[i] - my), stt += (t[i] - mt) * (t[i] - mt);
  return stt > 0 ? sty / stt : kNan;
}

void RunExperiment(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<ExperimentConfig>(args.config);
  const auto shpb_config_in = core::LoadConfig<shpb::ShpbConfig>(config.shpb);
  auto dic_config = core::LoadConfig<dic::DicConfig>(config.dic);
  std::vector<std::filesystem::path> inputs = shpb_config_in.Inputs();
  for (const auto& f : dic_config.Inputs()) inputs.push_back(f);
  inputs.insert(inputs.end(), {std::filesystem::path(args.config), config.shpb, config.dic});
  core::CheckOutputApart(args.out, inputs);
  std::vector<std::string> notes;
  if (dic_config.images.frame_rate && std::abs(*dic_config.images.frame_rate / config.frame_rate - 1) > 1e-9) {
    notes.push_back(fmt::format("the dic config's frame_rate {:.6g} is replaced by the experiment's {:.6g}", *dic_config.images.frame_rate,
                                config.frame_rate));
  }
  dic_config.images.frame_rate = config.frame_rate;
  dic_config.images.time_of_first_frame = config.trigger_offset;
  dic_config.roi.LoadMask();
  const shpb::BarRecord record = shpb::LoadRecord(shpb_config_in);
  const dic::Sequence sequence = dic::LoadSequence(dic_config.images);
  const std::vector<dic::Image>& frames = sequence.frames;
  try {
    dic_config.CheckFrames(frames.front().width, frames.front().height);
  } catch (const core::InputError& e) {
    throw core::LocatedIn(e, config.dic);
  }
  const int n_frames = static_cast<int>(frames.size());
  const auto time_of = [&](int k) { return sequence.times[static_cast<std::size_t>(k)]; };

  // The bars first: their peak tells whether the frames can be on this clock.
  shpb::ShpbConfig shpb_config = shpb_config_in;
  shpb_config.crack.reset();
  shpb::ReduceResult bars = shpb::Reduce(shpb_config, record);
  if (time_of(n_frames - 1) < bars.time_of_peak) {
    throw TimingError(args.config, "trigger_offset",
                      fmt::format("the {} frames end at {:.4g} us on the gauge clock, before the stress peak at {:.4g} us: the frame "
                                  "rate or the trigger offset cannot be right (or the camera stopped early)",
                                  n_frames, 1e6 * time_of(n_frames - 1), 1e6 * bars.time_of_peak),
                      "frame_rate and trigger_offset that put the frames over the loading");
  }

  auto out = core::OutputFolder::Begin(args.out, context.force, inputs);
  auto progress = context.MakeProgress();
  std::optional<TrackOutcome> dic;
  {
    auto sub = core::OutputFolder::Begin(out.File("dic"), false);
    dic = TrackInto(dic_config, sequence, sub, *progress);
    sub.Commit();
  }
  // The crack opened between the last frame without it and the first with it: its time is taken
  // as the middle of that interval (within half a frame interval of the truth).
  const std::optional<int> onset = dic->crack.onset_frame;
  if (onset) {
    const double t = 0.5 * (time_of(*onset - 1) + time_of(*onset));
    const double load = Interpolate(bars.time, bars.stress, t);
    if (!(load >= 0.05 * bars.peak_stress)) {
      throw TimingError(args.config, "trigger_offset",
                        fmt::format("the crack onset (before frame {}, {:.4g} us on the gauge clock) comes before the specimen is loaded "
                                    "(the stress there is {}): the frame rate or the trigger offset cannot be right",
                                    *onset, 1e6 * t,
                                    std::isfinite(load) ? fmt::format("{:.2g} % of its peak", 100 * load / bars.peak_stress)
                                                        : std::string("outside the analysed window")),
                        "frame_rate and trigger_offset that put the crack under load");
    }
    shpb_config.crack = shpb::CrackOptions{t};
    bars = shpb::Reduce(shpb_config, record);
  } else {
    notes.push_back("DIC found no crack: no crack-damage stress");
  }
  {
    auto sub = core::OutputFolder::Begin(out.File("shpb"), false);
    shpb::WriteReduction(sub, shpb_config, record, bars);
    sub.Commit();
  }

  // The join: every frame on the gauge clock with the bars' histories there.
  const std::size_t nf = frames.size();
  std::vector<double> frame(nf), time(nf), stress(nf), strain(nf), strain_rate(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    frame[k] = static_cast<double>(k);
    time[k] = time_of(static_cast<int>(k));
    stress[k] = Interpolate(bars.time, bars.stress, time[k]);
    strain[k] = Interpolate(bars.time, bars.strain, time[k]);
    strain_rate[k] = Interpolate(bars.time, bars.strain_rate, time[k]);
  }
  std::vector<core::CsvOutColumn> columns = {{"frame", frame},
                                             {"time_s", time},
                                             {"stress_Pa", stress},
                                             {"bar_strain", strain},
                                             {"bar_strain_rate_per_s", strain_rate}};
  // Each DIC gauge's strain rate over the bars' strain-rate plateau (before the crack), set
  // against the bars' plateau rate; strains compare as magnitudes (a gauge reads extension
  // positive, the bars compression).
  nlohmann::json dic_rates = nlohmann::json::object(), rate_ratios = nlohmann::json::object();
  std::vector<std::vector<double>> gauge_rates;
  for (std::size_t g = 0; g < dic_config.gauge.size(); ++g) {
    const std::vector<double>& e = dic->track.gauges[g];
    std::vector<double> rate(nf, kNan), tt, yy;
    for (std::size_t k = 1; k + 1 < nf; ++k) rate[k] = (e[k + 1] - e[k - 1]) / (time[k + 1] - time[k - 1]);
    for (std::size_t k = 0; k < nf; ++k) {
      const bool cracked = onset && static_cast<int>(k) >= *onset;
      if (!cracked && time[k] >= bars.plateau.start && time[k] <= bars.plateau.end && std::isfinite(e[k])) {
        tt.push_back(time[k]);
        yy.push_back(e[k]);
      }
    }
    const double slope = Slope(tt, yy);
    const std::string& name = dic_config.gauge[g].name;
    dic_rates[name] = std::isfinite(slope) ? nlohmann::json(slope) : nlohmann::json(nullptr);
    rate_ratios[name] = std::isfinite(slope) && bars.plateau.mean != 0 ? nlohmann::json(std::abs(slope) / bars.plateau.mean)
                                                                        : nlohmann::json(nullptr);
    if (!std::isfinite(slope)) {
      notes.push_back(fmt::format("gauge {}: fewer than 3 frames before the crack in the strain-rate plateau, no DIC strain rate", name));
    }
    gauge_rates.push_back(std::move(rate));
  }
  for (std::size_t g = 0; g < dic_config.gauge.size(); ++g) {
    columns.push_back({"dic_" + dic_config.gauge[g].name, dic->track.gauges[g]});
    columns.push_back({"dic_" + dic_config.gauge[g].name + "_rate_per_s", gauge_rates[g]});
  }
  core::WriteCsv(out.File("experiment.csv"), columns);

  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json results = {{"peak_stress_Pa", bars.peak_stress},
                            {"time_of_peak_s", bars.time_of_peak},
                            {"strain_at_peak", bars.strain_at_peak},
                            {"strain_rate_plateau_per_s", bars.plateau.mean},
                            {"equilibrium_ratio_at_peak", bars.equilibrium_ratio_at_peak},
                            {"frames", n_frames},
                            {"frame_interval_s", 1.0 / config.frame_rate},
                            {"first_frame_time_s", time_of(0)},
                            {"last_frame_time_s", time_of(n_frames - 1)},
                            {"crack_onset_frame", onset ? nlohmann::json(*onset) : nlohmann::json(nullptr)},
                            {"crack_onset_frame_time_s", onset ? nlohmann::json(time_of(*onset)) : nlohmann::json(nullptr)},
                            {"crack_time_s", optional(bars.crack_time)},
                            {"crack_onset_window_s", onset ? nlohmann::json({time_of(*onset - 1), time_of(*onset)}) : nlohmann::json(nullptr)},
                            {"crack_damage_stress_Pa", optional(bars.crack_damage_stress)},
                            {"crack_damage_ratio", optional(bars.crack_damage_ratio)},
                            {"dic_strain_rate_per_s", dic_rates},
                            {"dic_over_bar_strain_rate", rate_ratios}};
  notes.insert(notes.end(), bars.notes.begin(), bars.notes.end());
  results["notes"] = notes;
  nlohmann::json effective = core::ConfigToJson(config);
  core::WriteSummary(out, "experiment", results, effective);

  // The report page: stress and strain rate against time with the frames and the crack onset;
  // stress against the DIC strains (as the thesis plots the dynamic UCT); the strain field
  // before and after the crack.
  const bool disc = shpb_config.specimen.kind == shpb::SpecimenKind::kDisc;
  core::LinePlot history;
  history.title = "stress and strain rate on the gauge clock";
  history.x_label = "time (us)";
  history.y_label = disc ? "indirect tensile stress (MPa)" : "stress (MPa)";
  history.y2_label = "strain rate (1/s)";
  history.series = {core::Series("stress (bars)", core::Scaled(bars.time, 1e6), core::Scaled(bars.stress, 1e-6)),
                    core::Series("strain rate (bars)", core::Scaled(bars.time, 1e6), bars.strain_rate, core::SeriesStyle::kLines, true),
                    core::Series("frames", core::Scaled(time, 1e6), core::Scaled(stress, 1e-6), core::SeriesStyle::kPoints)};
  if (onset) history.markers.push_back({1e6 * *bars.crack_time, fmt::format("crack (before frame {})", *onset)});
  const double span = time.back() - time.front();
  history.x_range = std::pair{1e6 * (time.front() - 0.05 * span), 1e6 * (time.back() + 0.05 * span)};
  core::WriteLinePlot(history, out.File("history.png"));

  // Up to the first cracked frame (after it a gauge across the crack reads its opening), and
  // the bars' curve up to the same time.
  const std::size_t shown = onset ? static_cast<std::size_t>(*onset) + 1 : nf;
  core::LinePlot curves;
  curves.title = "stress against strain up to the crack";
  curves.x_label = "strain (-): DIC gauges extension positive, bars compression positive";
  curves.y_label = history.y_label;
  std::vector<double> bar_strain, bar_stress;
  for (std::size_t i = 0; i < bars.time.size() && bars.time[i] <= time[shown - 1]; ++i) {
    bar_strain.push_back(bars.strain[i]);
    bar_stress.push_back(1e-6 * bars.stress[i]);
  }
  curves.series.push_back(core::Series("bars", bar_strain, bar_stress));
  for (std::size_t g = 0; g < dic_config.gauge.size(); ++g) {
    std::vector<double> x, y;
    for (std::size_t k = 0; k < shown; ++k) {
      if (!std::isfinite(stress[k])) continue;
      x.push_back(dic->track.gauges[g][k]);
      y.push_back(1e-6 * stress[k]);
    }
    curves.series.push_back(core::Series("DIC " + dic_config.gauge[g].name, x, y, core::SeriesStyle::kLinesPoints));
  }
  core::WriteLinePlot(curves, out.File("stress_strain.png"));

  std::vector<std::filesystem::path> panels = {out.File("history.png"), out.File("stress_strain.png")};
  const auto overlay = [&](int k) { return out.File("dic") / fmt::format("{}_frame_{:04d}.png", dic_config.output.field, k); };
  if (onset && std::filesystem::exists(overlay(*onset - 1))) panels.push_back(overlay(*onset - 1));
  if (std::filesystem::exists(overlay(n_frames - 1))) panels.push_back(overlay(n_frames - 1));
  core::WritePage(fmt::format("rocklab experiment: {}", std::filesystem::path(args.config).filename().string()), panels, 2, 800,
                  out.File("report.png"));
  out.Commit();
  if (!context.quiet) {
    for (const auto& note : notes) std::cerr << "rocklab: note: " << note << '\n';
    std::cout << fmt::format("peak stress {:.4g} MPa at {:.4g} us, plateau strain rate {:.4g} /s\n", 1e-6 * bars.peak_stress,
                             1e6 * bars.time_of_peak, bars.plateau.mean);
    if (onset) {
      std::cout << fmt::format("crack: first seen in frame {}, at {:.4g} us on the gauge clock (+- half a frame); crack-damage stress "
                               "{:.4g} MPa ({:.1f} % of the peak)\n",
                               *onset, 1e6 * *bars.crack_time, 1e-6 * *bars.crack_damage_stress, 100 * *bars.crack_damage_ratio);
    }
    for (auto it = rate_ratios.begin(); it != rate_ratios.end(); ++it) {
      if (!it.value().is_null()) std::cout << fmt::format("DIC gauge {}: strain rate {:.3f} x the bars'\n", it.key(), it.value().get<double>());
    }
    std::cout << "results in " << out.final_path().string() << '\n';
  }
}

}  // namespace

void RegisterExperiment(CLI::App& app, AppContext& context) {
  AddConfigCommand(app, "experiment",
                   "A dynamic test's gauge record and frames on one clock: stress against DIC strain, crack onset, crack-damage stress",
                   "experiment config (TOML)", [&context](const ConfigArgs& args) { RunExperiment(args, context); });
}

void RegisterSynthExperiment(CLI::App& synth, AppContext& context) {
  AddConfigCommand(synth, "experiment", "A virtual experiment: bar record and speckle frames of one specimen with a crack at a known time",
                   "synth experiment config (TOML)", [&context](const ConfigArgs& args) { RunSynthExperiment(args, context); });
}

}  // namespace rocklab::apps
