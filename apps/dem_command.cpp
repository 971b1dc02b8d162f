#include "apps/dem_command.hpp"

#include <chrono>
#include <filesystem>
#include <optional>
#include <iostream>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/output_folder.hpp"
#include "core/plot.hpp"
#include "dem/config.hpp"
#include "dem/scene.hpp"
#include "dem/vtk.hpp"

namespace rocklab::apps {

namespace {

void WriteHistory(const core::OutputFolder& out, const dem::SceneResult& r, bool uct) {
  const std::size_t n = r.history.size();
  std::vector<const char*> names = {"time_s", "platen_displacement_m", "force_N", "stress_Pa", "axial_strain"};
  if (uct) {
    names.push_back("lateral_strain");
    names.push_back("volumetric_strain");
  }
  for (const char* e : {"broken_tension", "broken_shear", "kinetic_energy_J", "bond_energy_J", "contact_energy_J",
                        "friction_work_J", "damping_work_J", "boundary_work_J"}) {
    names.push_back(e);
  }
  std::vector<std::vector<double>> col(names.size(), std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const dem::HistoryRow& h = r.history[i];
    std::vector<double> values = {h.time, h.displacement, h.force, h.stress, h.strain};
    if (uct) {
      values.push_back(h.lateral_strain);
      values.push_back(h.volumetric_strain);
    }
    for (const double v : {static_cast<double>(h.broken_tension), static_cast<double>(h.broken_shear), h.energies.kinetic,
                           h.energies.bond, h.energies.contact, h.energies.friction, h.energies.damping,
                           h.energies.boundary}) {
      values.push_back(v);
    }
    for (std::size_t c = 0; c < names.size(); ++c) col[c][i] = values[c];
  }
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < names.size(); ++c) columns.push_back({names[c], col[c]});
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
  const bool uct = config.scene.kind == dem::SceneKind::kUct;
  // VTK files as the run goes (output.vtk_every) and of the last state; the disc's damage map.
  std::vector<std::pair<double, std::string>> vtk;
  if (config.output.vtk) std::filesystem::create_directories(out.File("vtk"));
  std::optional<core::ParticleMap> damage;
  const dem::SceneObserver observe = [&](const dem::Engine& e) {
    const std::vector<double> d = dem::BondDamage(e);
    if (config.output.vtk && (vtk.empty() || vtk.back().first != e.time())) {
      const std::string name = fmt::format("particles_{:09d}.vtu", e.steps());
      core::WriteFileAtomic(out.File("vtk") / name, dem::ParticlesVtu(e.particles(), d));
      vtk.emplace_back(e.time(), name);
    }
    if (!uct && config.output.damage_png) {
      core::ParticleMap m;
      const dem::Particles& p = e.particles();
      for (std::size_t k = 0; k < p.size(); ++k) {
        m.x.push_back(p.position[k].x);
        m.y.push_back(p.position[k].y);
        m.radius.push_back(p.radius[k]);
      }
      m.value = d;
      m.title = fmt::format("damage at t = {:.4g} ms ({} bonds broken)", e.time() * 1e3, e.breaks().size());
      m.label = "lost bonds";
      damage = std::move(m);
    }
  };
  const dem::SceneResult r = dem::RunScene(config, *progress, observe);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteHistory(out, r, uct);
  WriteCracks(out, r);
  if (!vtk.empty()) core::WriteFileAtomic(out.File("particles.pvd"), dem::VtkCollection([&] {
    auto files = vtk;
    for (auto& f : files) f.second = "vtk/" + f.second;
    return files;
  }()));
  if (damage) core::WriteParticleMap(*damage, out.File("damage.png"));
  std::size_t tension = 0, shear = 0;
  for (const auto& b : r.breaks) (b.mode == dem::BreakMode::kTension ? tension : shear)++;
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json results = {{"peak_stress_Pa", r.peak_stress},
                            {"strain_at_peak", r.strain_at_peak},
                            {"crack_damage_stress_Pa", optional(r.crack_damage_stress)},
                            {"crack_damage_time_s", optional(r.crack_damage_time)},
                            {"crack_origin_m", r.crack_origin ? nlohmann::json::array({r.crack_origin->x, r.crack_origin->y, r.crack_origin->z})
                                                              : nlohmann::json(nullptr)},
                            {"youngs_modulus_Pa", optional(r.youngs_modulus)},
                            {"poisson_ratio", optional(r.poisson_ratio)},
                            {"porosity", r.porosity},
                            {"contact_number", r.contact_number},
                            {"floaters_removed", r.floaters_removed},
                            {"notes", r.notes},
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
