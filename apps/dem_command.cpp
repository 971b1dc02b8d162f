#include "apps/dem_command.hpp"

#include <chrono>
#include <iostream>

#include <fmt/format.h>

#include "core/csv.hpp"
#include "core/output_folder.hpp"
#include "dem/config.hpp"
#include "dem/scene.hpp"

namespace rocklab::apps {

namespace {

void WriteHistory(const core::OutputFolder& out, const dem::SceneResult& r) {
  const std::size_t n = r.history.size();
  std::vector<std::vector<double>> col(13, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const dem::HistoryRow& h = r.history[i];
    const double values[13] = {h.time, h.displacement, h.force, h.stress, h.strain,
                               static_cast<double>(h.broken_tension), static_cast<double>(h.broken_shear),
                               h.energies.kinetic, h.energies.bond, h.energies.contact, h.energies.friction,
                               h.energies.damping, h.energies.boundary};
    for (std::size_t c = 0; c < 13; ++c) col[c][i] = values[c];
  }
  const char* names[13] = {"time_s", "platen_displacement_m", "force_N", "stress_Pa", "strain",
                           "broken_tension", "broken_shear", "kinetic_energy_J", "bond_energy_J",
                           "contact_energy_J", "friction_work_J", "damping_work_J", "boundary_work_J"};
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < 13; ++c) columns.push_back({names[c], col[c]});
  core::WriteCsv(out.File("history.csv"), columns);
}

void WriteCracks(const core::OutputFolder& out, const dem::SceneResult& r) {
  const std::size_t n = r.breaks.size();
  std::vector<std::vector<double>> col(9, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const dem::BreakEvent& b = r.breaks[i];
    const double values[9] = {b.time, b.position.x, b.position.y, b.position.z, b.normal.x, b.normal.y, b.normal.z,
                              b.mode == dem::BreakMode::kTension ? 1.0 : 2.0, b.stress};
    for (std::size_t c = 0; c < 9; ++c) col[c][i] = values[c];
  }
  const char* names[9] = {"time_s", "x_m", "y_m", "z_m", "nx", "ny", "nz", "mode_1tension_2shear", "stress_at_break_Pa"};
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < 9; ++c) columns.push_back({names[c], col[c]});
  core::WriteCsv(out.File("cracks.csv"), columns);
}

void RunDem(const ConfigArgs& args, const AppContext& context) {
  const auto config = core::LoadConfig<dem::SceneConfig>(args.config);
  auto out = core::OutputFolder::Begin(args.out, context.force);
  auto progress = context.MakeProgress();
  const auto t0 = std::chrono::steady_clock::now();
  const dem::SceneResult r = dem::RunScene(config, *progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteHistory(out, r);
  WriteCracks(out, r);
  std::size_t tension = 0, shear = 0;
  for (const auto& b : r.breaks) (b.mode == dem::BreakMode::kTension ? tension : shear)++;
  nlohmann::json results = {{"peak_stress_Pa", r.peak_stress},
                            {"strain_at_peak", r.strain_at_peak},
                            {"broken_bonds_tension", tension},
                            {"broken_bonds_shear", shear},
                            {"particles", r.particles},
                            {"bonds", r.bonds},
                            {"steps", r.steps},
                            {"time_step_s", r.time_step},
                            {"wall_time_s", wall},
                            {"stopped_by", r.stop_rule ? "post-peak drop" : "max_strain"}};
  core::WriteSummary(out, "dem run", results, core::ConfigToJson(config));
  out.Commit();
  if (!context.quiet) {
    std::cout << fmt::format("{} particles, {} bonds, {} steps of {:.3g} s: peak stress {:.4g} MPa at strain {:.3g}; "
                             "{} bonds broke in tension, {} in shear ({})\n",
                             r.particles, r.bonds, r.steps, r.time_step, r.peak_stress * 1e-6, r.strain_at_peak, tension,
                             shear, r.stop_rule ? "stopped after the peak" : "stopped at max_strain");
    std::cout << "results in " << out.final_path().string() << '\n';
  }
}

}  // namespace

void RegisterDem(CLI::App& app, AppContext& context) {
  CLI::App* dem = app.add_subcommand("dem", "Bonded-particle DEM simulations of the lab tests");
  dem->require_subcommand(1)->fallthrough();
  AddConfigCommand(*dem, "run", "Run a scene (bdt, uct) to its stop rule", "scene file (TOML)",
                   [&context](const ConfigArgs& args) { RunDem(args, context); });
}

}  // namespace rocklab::apps
