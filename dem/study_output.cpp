// dem study's files: realisations.csv, the crack pictures, the Weibull plot and summary.json.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/plot.hpp"
#include "dem/grains.hpp"
#include "dem/output.hpp"
#include "dem/output_detail.hpp"
#include "dem/shpb_reduction.hpp"
#include "dem/vtk.hpp"

namespace rocklab::dem {

using detail::Section;
using detail::Stats;

namespace {

// The Weibull fit of some strengths, or null with the reason in `notes`.
nlohmann::json Fit(const std::vector<double>& x, const std::string& what,
                   std::vector<std::string>& notes) {
  try {
    const WeibullFit f = FitWeibull(x);
    const auto finite = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    return {{"modulus", finite(f.modulus)},
            {"scale_Pa", f.scale},
            {"modulus_interval", {finite(f.modulus_low), finite(f.modulus_high)}},
            {"confidence", f.confidence},
            {"samples", f.samples}};
  } catch (const core::InputError& e) {
    notes.push_back(fmt::format("no Weibull fit of the {}: {}", what, e.what()));
    return nullptr;
  }
}

// The Weibull probability plot of the strengths (ln(-ln(1 - F)) against ln sigma, F by the
// median rank (i - 0.3) / (n + 0.4)) with the fitted line m (ln sigma - ln eta0).
void WriteWeibullPlot(std::vector<double> x, const nlohmann::json& fit,
                      const std::filesystem::path& png) {
  std::sort(x.begin(), x.end());
  core::PlotSeries points;
  points.label = "realisations";
  points.style = core::SeriesStyle::kPoints;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = (static_cast<double>(i) + 0.7) / (n + 0.4);
    points.x.push_back(x[i] * 1e-6);
    points.y.push_back(std::log(-std::log1p(-f)));
  }
  core::LinePlot plot;
  plot.title = "Weibull plot of the peak strengths";
  plot.x_label = "peak stress (MPa)";
  plot.y_label = "ln(-ln(1 - F))";
  plot.log_x = true;
  plot.x_range = std::pair{x.front() * 0.95e-6, x.back() * 1.05e-6};
  plot.series.push_back(points);
  if (!fit.is_null() && fit["modulus"].is_number()) {
    const double m = fit["modulus"], eta = fit["scale_Pa"];
    core::PlotSeries line;
    line.label = fmt::format("fit: m = {:.3g}, eta0 = {:.4g} MPa", m, eta * 1e-6);
    for (const double s : {x.front() * 0.95, x.back() * 1.05}) {
      line.x.push_back(s * 1e-6);
      line.y.push_back(m * (std::log(s) - std::log(eta)));
    }
    plot.series.push_back(line);
  }
  core::WriteLinePlot(plot, png);
}

// A study's realisations as the columns of realisations.csv and the lists of its statistics.
struct StudyTable {
  static constexpr const char* kNames[] = {"realisation",
                                           "seed",
                                           "ok",
                                           "peak_stress_Pa",
                                           "crack_damage_stress_Pa",
                                           "crack_damage_over_peak",
                                           "crack_start",
                                           "crack_start_abs_y_over_R",
                                           "tortuosity",
                                           "main_crack_breaks",
                                           "broken_tension",
                                           "broken_shear",
                                           "broken_cement",
                                           "broken_grain",
                                           "steps",
                                           "wall_time_s",
                                           "youngs_modulus_Pa",
                                           "poisson_ratio"};
  static constexpr std::size_t kColumns = std::size(kNames), kStartColumn = 6;
  std::vector<std::vector<double>> col;
  std::vector<std::string> start_names;  // the crack_start column (empty: the run failed)
  std::vector<double> peaks, damages, ratios, tortuosity, cement_share, valid_peaks, moduli,
      poisson;
  std::map<std::string, int> starts{{"contact", 0}, {"between", 0}, {"centre", 0}, {"none", 0}};
  nlohmann::json failed = nlohmann::json::array();
  std::size_t tension_total = 0, shear_total = 0;

  StudyTable(const SceneConfig& config, const std::vector<Realisation>& runs)
      : col(kColumns, std::vector<double>(runs.size(), std::numeric_limits<double>::quiet_NaN())),
        start_names(runs.size()) {
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Realisation& r = runs[k];
      col[0][k] = static_cast<double>(k);
      col[1][k] = static_cast<double>(r.seed);
      col[2][k] = r.ok ? 1 : 0;
      col[15][k] = r.wall_time;
      if (!r.ok) {
        failed.push_back({{"realisation", k}, {"seed", r.seed}, {"reason", r.failure}});
        continue;
      }
      Add(config, k, r);
    }
  }

  void Write(const std::filesystem::path& file) const {
    std::vector<core::CsvOutColumn> columns;
    for (std::size_t c = 0; c < kColumns; ++c) {
      columns.push_back(c == kStartColumn ? core::CsvOutColumn{kNames[c], {}, start_names}
                                          : core::CsvOutColumn{kNames[c], col[c]});
    }
    core::WriteCsv(file, columns);
  }

 private:
  // Realisation k, which ran.
  void Add(const SceneConfig& config, std::size_t k, const Realisation& r) {
    const SceneResult& s = r.result;
    std::size_t tension = 0, shear = 0;
    for (const BreakEvent& e : s.breaks) (e.mode == BreakMode::kTension ? tension : shear)++;
    tension_total += tension;
    shear_total += shear;
    col[3][k] = s.peak_stress;
    peaks.push_back(s.peak_stress);
    if (config.Disc() && s.valid_split) valid_peaks.push_back(s.peak_stress);
    if (s.crack_damage_stress) {
      col[4][k] = *s.crack_damage_stress;
      col[5][k] = *s.crack_damage_stress / s.peak_stress;
      damages.push_back(*s.crack_damage_stress);
      ratios.push_back(col[5][k]);
    }
    AddStart(k, r.start);
    if (s.crack_origin) col[7][k] = std::abs(s.crack_origin->y) / (0.5 * config.specimen.diameter);
    col[8][k] = r.crack.tortuosity;
    if (std::isfinite(r.crack.tortuosity)) tortuosity.push_back(r.crack.tortuosity);
    col[9][k] = static_cast<double>(r.crack.breaks);
    col[10][k] = static_cast<double>(tension);
    col[11][k] = static_cast<double>(shear);
    col[12][k] = static_cast<double>(r.broken_cement);
    col[13][k] = static_cast<double>(r.broken_grain);
    if (!s.breaks.empty() && s.grains > 0)
      cement_share.push_back(static_cast<double>(r.broken_cement) /
                             static_cast<double>(s.breaks.size()));
    col[14][k] = static_cast<double>(s.steps);
    if (s.youngs_modulus) moduli.push_back(col[16][k] = *s.youngs_modulus);
    if (s.poisson_ratio) poisson.push_back(col[17][k] = *s.poisson_ratio);
  }

  void AddStart(std::size_t k, CrackStart start) {
    const std::string name(core::EnumToString(start));
    start_names[k] = name;
    ++starts[name];
  }
};

// The crack paths: each realisation's last state, its particles coloured by lost bonds.
void WriteCrackPictures(const std::vector<Realisation>& runs, const core::OutputFolder& out) {
  std::filesystem::create_directories(out.File("cracks"));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Realisation& r = runs[k];
    if (!r.ok || r.positions.empty()) continue;
    Particles p;
    for (std::size_t q = 0; q < r.positions.size(); ++q) p.Add(r.positions[q], r.radii[q], 1.0);
    core::ParticleMap m = Section(p, r.damage);
    m.title = fmt::format("seed {}: peak {:.3g} MPa, tortuosity {:.3g}", r.seed,
                          r.result.peak_stress * 1e-6, r.crack.tortuosity);
    m.label = "lost bonds";
    m.width_px = 500;
    core::WriteParticleMap(m, out.File("cracks") / fmt::format("realisation_{:03d}.png", k));
  }
}

nlohmann::json StudyResults(const StudyTable& t, std::size_t realisations, bool disc, double wall,
                            const nlohmann::json& peak_fit, std::vector<std::string>& notes) {
  const double ok = static_cast<double>(t.peaks.size());
  nlohmann::json start_fraction = nlohmann::json::object();
  for (const auto& [name, n] : t.starts) start_fraction[name] = n / ok;
  const nlohmann::json none(nullptr);
  return {{"realisations", realisations},
          {"succeeded", t.peaks.size()},
          {"failed", t.failed},
          {"peak_stress_Pa", Stats(t.peaks)},
          {"peak_stress_weibull", peak_fit},
          {"crack_damage_stress_Pa", Stats(t.damages)},
          {"crack_damage_weibull", Fit(t.damages, "crack-damage stresses", notes)},
          {"crack_damage_over_peak", Stats(t.ratios)},
          {"crack_start_fraction", disc ? start_fraction : none},
          {"valid_tensile_tests", disc ? nlohmann::json(t.valid_peaks.size()) : none},
          {"peak_stress_valid_Pa", disc ? Stats(t.valid_peaks) : none},
          {"youngs_modulus_Pa", disc ? none : Stats(t.moduli)},
          {"poisson_ratio", disc ? none : Stats(t.poisson)},
          {"tortuosity", Stats(t.tortuosity)},
          {"broken_cement_fraction", Stats(t.cement_share)},
          {"broken_bonds_tension", t.tension_total},
          {"broken_bonds_shear", t.shear_total},
          {"wall_time_s", wall},
          {"notes", notes}};
}

}  // namespace

StudyOutcome StudyAndWrite(const SceneConfig& config, int realisations, int threads,
                           const core::OutputFolder& out, core::Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Realisation> runs = RunStudy(config, realisations, threads, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool disc = config.Disc();
  StudyTable table(config, runs);
  table.Write(out.File("realisations.csv"));
  if (table.peaks.empty()) {
    throw core::RuntimeFailure(
        fmt::format("all {} realisations failed; the first: {}", runs.size(), runs[0].failure));
  }
  WriteCrackPictures(runs, out);
  std::vector<std::string> notes;
  const nlohmann::json peak_fit = Fit(table.peaks, "peak stresses", notes);
  const nlohmann::json results = StudyResults(table, runs.size(), disc, wall, peak_fit, notes);
  if (table.peaks.size() >= 3) WriteWeibullPlot(table.peaks, peak_fit, out.File("weibull.png"));
  core::WriteSummary(out, "dem study", results, core::ConfigToJson(config));
  return StudyOutcome{results, table.peaks.size(), runs.size(),
                      disc ? table.valid_peaks.size() : table.peaks.size(),
                      table.starts["contact"]};
}

}  // namespace rocklab::dem
