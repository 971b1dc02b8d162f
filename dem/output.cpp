#include "dem/output.hpp"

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
#include "dem/output_detail.hpp"
#include "dem/shpb_reduction.hpp"
#include "dem/vtk.hpp"

namespace rocklab::dem {

namespace {

double MeanOf(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// summary.json's results of a run.
nlohmann::json RunResults(const SceneConfig& config, const SceneResult& r, double wall,
                          std::size_t tension, std::size_t shear, std::size_t cement) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"peak_stress_Pa", r.peak_stress},
          {"strain_at_peak", r.strain_at_peak},
          {"crack_damage_stress_Pa", optional(r.crack_damage_stress)},
          {"crack_damage_time_s", optional(r.crack_damage_time)},
          {"crack_origin_m",
           r.crack_origin
               ? nlohmann::json::array({r.crack_origin->x, r.crack_origin->y, r.crack_origin->z})
               : nlohmann::json(nullptr)},
          {"crack_start_y_over_R", optional(r.crack_start)},
          {"valid_tensile_test",
           config.Disc() ? nlohmann::json(r.valid_split) : nlohmann::json(nullptr)},
          {"warnings", r.warnings},
          {"youngs_modulus_Pa", optional(r.youngs_modulus)},
          {"poisson_ratio", optional(r.poisson_ratio)},
          {"porosity", r.porosity},
          {"contact_number", r.contact_number},
          {"floaters_removed", r.floaters_removed},
          {"notes", r.notes},
          {"broken_bonds_tension", tension},
          {"broken_bonds_shear", shear},
          {"grains", r.grains},
          {"grain_bonds", r.grain_bonds},
          {"cement_bonds", r.cement_bonds},
          {"broken_cement_bonds", cement},
          {"broken_grain_bonds", r.grains > 0 ? tension + shear - cement : 0},
          {"particles", r.particles},
          {"bonds", r.bonds},
          {"slit_joints", r.slit_joints},
          {"steps", r.steps},
          {"time_step_s", r.time_step},
          {"wall_time_s", wall},
          {"quasi_static", r.quasi_static},
          {"strain_per_wave_crossing", r.strain_per_wave_crossing},
          {"stopped_by", r.stopped_early                         ? "stopped by the caller"
                         : r.stop_rule                           ? "post-peak drop"
                         : config.scene.kind == SceneKind::kShpb ? "end of the pulse"
                                                                 : "max_strain"}};
}

}  // namespace

namespace detail {

// The particles of a section through the specimen (the disc's mid-plane, the cylinder's x-y
// plane through its axis) seen along z, each with `value` and, if given, its mark.
core::ParticleMap Section(const Particles& p, const std::vector<double>& value,
                          const std::vector<std::uint8_t>& marks) {
  double rmax = 0;
  for (const double r : p.radius) rmax = std::max(rmax, r);
  core::ParticleMap m;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (std::abs(p.position[k].z) > rmax) continue;
    m.x.push_back(p.position[k].x);
    m.y.push_back(p.position[k].y);
    m.radius.push_back(p.radius[k]);
    m.value.push_back(value[k]);
    if (!marks.empty()) m.marked.push_back(marks[k]);
  }
  return m;
}

// Mean, sample standard deviation, range and count of some values; null for none.
nlohmann::json Stats(const std::vector<double>& v) {
  double mean = 0, var = 0, lo = 1e300, hi = -1e300;
  for (const double x : v) mean += x, lo = std::min(lo, x), hi = std::max(hi, x);
  if (v.empty()) return nullptr;
  mean /= static_cast<double>(v.size());
  for (const double x : v) var += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
  return {{"mean", mean}, {"std", sd}, {"min", lo}, {"max", hi}, {"count", v.size()}};
}

}  // namespace detail

using detail::Section;
using detail::Stats;

void WriteHistory(const core::OutputFolder& out, const SceneResult& r, bool uct) {
  const std::size_t n = r.history.size();
  std::vector<const char*> names = {"time_s",        "platen_displacement_m", "force_N",
                                    "front_force_N", "back_force_N",          "stress_Pa",
                                    "axial_strain"};
  if (uct) {
    names.push_back("lateral_strain");
    names.push_back("volumetric_strain");
  }
  for (const char* e :
       {"broken_tension", "broken_shear", "kinetic_energy_J", "bond_energy_J", "contact_energy_J",
        "friction_work_J", "damping_work_J", "boundary_work_J"}) {
    names.push_back(e);
  }
  std::vector<std::vector<double>> col(names.size(), std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const HistoryRow& h = r.history[i];
    std::vector<double> values = {h.time,       h.displacement, h.force, h.front_force,
                                  h.back_force, h.stress,       h.strain};
    if (uct) {
      values.push_back(h.lateral_strain);
      values.push_back(h.volumetric_strain);
    }
    for (const double v :
         {static_cast<double>(h.broken_tension), static_cast<double>(h.broken_shear),
          h.energies.kinetic, h.energies.bond, h.energies.contact, h.energies.friction,
          h.energies.damping, h.energies.boundary}) {
      values.push_back(v);
    }
    for (std::size_t c = 0; c < names.size(); ++c) col[c][i] = values[c];
  }
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < names.size(); ++c) columns.push_back({names[c], col[c]});
  core::WriteCsv(out.File("history.csv"), columns);
}

void WriteCracks(const core::OutputFolder& out, const SceneResult& r) {
  const std::size_t n = r.breaks.size();
  constexpr std::size_t kColumns = 12, kModeColumn = 7;
  std::vector<std::vector<double>> col(kColumns, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const BreakEvent& b = r.breaks[i];
    const double values[kColumns] = {b.time,
                                     b.position.x,
                                     b.position.y,
                                     b.position.z,
                                     b.normal.x,
                                     b.normal.y,
                                     b.normal.z,
                                     0.0,  // the mode: a column of names
                                     b.stress,
                                     static_cast<double>(b.grain_i),
                                     static_cast<double>(b.grain_j),
                                     b.grain_i != b.grain_j ? 1.0 : 0.0};
    for (std::size_t c = 0; c < kColumns; ++c) col[c][i] = values[c];
  }
  const char* names[kColumns] = {
      "time_s",  "x_m",     "y_m",   "z_m", "nx", "ny", "nz", "mode", "stress_at_break_Pa",
      "grain_i", "grain_j", "cement"};
  std::vector<std::string> modes(n);
  for (std::size_t i = 0; i < n; ++i) modes[i] = core::EnumToString(r.breaks[i].mode);
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < kColumns; ++c) {
    columns.push_back(c == kModeColumn ? core::CsvOutColumn{names[c], {}, modes}
                                       : core::CsvOutColumn{names[c], col[c]});
  }
  core::WriteCsv(out.File("cracks.csv"), columns);
}

// shpb: the gauges' record (signals.csv, strains, compression positive) and the reduce config
// that reads it (shpb.toml), so that the simulated test is reduced by the code that reduces a
// measured one: `rocklab shpb reduce OUT/shpb.toml --out DIR`.
void WriteBarRecord(const core::OutputFolder& out, const SceneConfig& c, const BarSignals& s) {
  const std::vector<core::CsvOutColumn> columns = {
      {"time_s", s.time}, {"incident", s.incident}, {"transmitted", s.transmitted}};
  core::WriteCsv(out.File("signals.csv"), columns);
  core::WriteFileAtomic(out.File("shpb.toml"),
                        core::ConfigToToml(ShpbReduction(c, "signals.csv"), kShpbReductionHeader));
}

namespace {

// The disc's last state as a map of its spheres, each coloured by its fraction of lost bonds.
core::ParticleMap DamageMap(const Engine& e, std::vector<double>&& damage) {
  core::ParticleMap m;
  const Particles& p = e.particles();
  m.x.resize(p.size());
  m.y.resize(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    m.x[k] = p.position[k].x;
    m.y[k] = p.position[k].y;
  }
  m.radius = p.radius;
  m.value = std::move(damage);
  m.title =
      fmt::format("damage at t = {:.4g} ms ({} bonds broken)", e.time() * 1e3, e.breaks().size());
  m.label = "lost bonds";
  return m;
}

}  // namespace

RunOutcome RunAndWrite(const SceneConfig& config, const core::OutputFolder& out,
                       core::Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool uct = !config.Disc();
  // VTK files as the run goes (output.vtk_every) and of the last state; the disc's damage map.
  std::vector<std::pair<double, std::string>> vtk;
  if (config.output.vtk) std::filesystem::create_directories(out.File("vtk"));
  std::optional<core::ParticleMap> damage;
  const SceneObserver observe = [&](const Engine& e, Observed call) {
    const bool vtu = config.output.vtk && (vtk.empty() || vtk.back().first != e.time());
    const bool map = call == Observed::kLast && !uct && config.output.damage_png;
    if (!vtu && !map) return;
    std::vector<double> d = BondDamage(e);
    if (vtu) {
      const std::string step = fmt::format("{:09d}.vtu", e.steps());
      core::WriteFileAtomic(out.File("vtk") / ("particles_" + step),
                            ParticlesVtu(e.particles(), d));
      std::vector<Bond> bonds(e.bond_count());
      for (std::size_t k = 0; k < bonds.size(); ++k) bonds[k] = e.bond(k);
      core::WriteFileAtomic(out.File("vtk") / ("bonds_" + step), BondsVtu(e.particles(), bonds));
      vtk.emplace_back(e.time(), step);
    }
    if (map) damage = DamageMap(e, std::move(d));
  };
  // One run in this process: its packing is not kept in memory (the disk cache still serves).
  SceneResult r = RunScene(config, progress, observe, PackingMemory::kDoNotKeep);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteHistory(out, r, uct);
  WriteCracks(out, r);
  if (!vtk.empty()) {
    for (const char* series : {"particles", "bonds"}) {
      auto files = vtk;
      for (auto& f : files) f.second = fmt::format("vtk/{}_{}", series, f.second);
      core::WriteFileAtomic(out.File(fmt::format("{}.pvd", series)), VtkCollection(files));
    }
    core::WriteFileAtomic(out.File("cracks.vtu"), CracksVtu(r.breaks));
  }
  if (damage) core::WriteParticleMap(*damage, out.File("damage.png"));
  if (r.bar_signals) WriteBarRecord(out, config, *r.bar_signals);
  const nlohmann::json results = RunSummary(config, r, wall);
  core::WriteSummary(out, "dem run", results, core::ConfigToJson(config));
  return RunOutcome{std::move(r), results, results.at("broken_bonds_tension").get<std::size_t>(),
                    results.at("broken_bonds_shear").get<std::size_t>()};
}

nlohmann::json RunSummary(const SceneConfig& config, const SceneResult& r, double wall) {
  std::size_t tension = 0, shear = 0, cement = 0;
  for (const auto& b : r.breaks) {
    (b.mode == BreakMode::kTension ? tension : shear)++;
    cement += b.grain_i != b.grain_j ? 1 : 0;
  }
  return RunResults(config, r, wall, tension, shear, cement);
}

void RequireGrains(const SceneConfig& config) {
  if (!config.grains.enabled) {
    throw core::InputError(core::Error{core::Location{{}, 0, 0, "grains.enabled"},
                                       "grains.enabled is false: no grains to draw",
                                       "[grains] enabled = true with r_min and r_max"});
  }
}

namespace {

// grains.csv: one grain a row.
void WriteGrainTable(const GrainMap& map, const std::vector<GrainShape>& shapes,
                     const std::filesystem::path& file) {
  const char* names[] = {"grain",
                         "parent",
                         "centre_x_m",
                         "centre_y_m",
                         "centre_z_m",
                         "radius_x_m",
                         "radius_y_m",
                         "radius_z_m",
                         "particles",
                         "normal_stiffness_Pa_per_m",
                         "shear_stiffness_Pa_per_m",
                         "tensile_strength_Pa",
                         "shear_strength_Pa",
                         "spread_x_m",
                         "spread_y_m",
                         "spread_z_m",
                         "aspect_ratio",
                         "cement_turn"};
  constexpr std::size_t kColumns = std::size(names);
  const std::size_t g = map.grains.size();
  std::vector<std::vector<double>> col(kColumns, std::vector<double>(g));
  for (std::size_t k = 0; k < g; ++k) {
    const Grain& gr = map.grains[k];
    const GrainShape& s = shapes[k];
    const double values[kColumns] = {static_cast<double>(k),
                                     static_cast<double>(gr.parent),
                                     gr.centre.x,
                                     gr.centre.y,
                                     gr.centre.z,
                                     gr.radii.x,
                                     gr.radii.y,
                                     gr.radii.z,
                                     static_cast<double>(gr.particles),
                                     gr.mean.normal_stiffness,
                                     gr.mean.shear_stiffness,
                                     gr.mean.tensile_strength,
                                     gr.mean.shear_strength,
                                     s.spread.x,
                                     s.spread.y,
                                     s.spread.z,
                                     s.aspect,
                                     static_cast<double>(gr.turn)};
    for (std::size_t c = 0; c < kColumns; ++c) col[c][k] = values[c];
  }
  std::vector<core::CsvOutColumn> columns;
  for (std::size_t c = 0; c < kColumns; ++c) columns.push_back({names[c], col[c]});
  core::WriteCsv(file, columns);
}

// The grain statistics of summary.json.
nlohmann::json GrainResults(const Specimen& sp, const std::vector<GrainShape>& shapes,
                            const std::vector<std::uint8_t>& boundary, double seconds) {
  const GrainMap& map = *sp.grains;
  const Particles& p = sp.particles;
  const std::size_t g = map.grains.size();
  std::vector<double> sizes, aspects, strengths, sx, sy, sz;
  for (std::size_t k = 0; k < g; ++k) {
    sizes.push_back(map.grains[k].particles);
    strengths.push_back(map.grains[k].mean.tensile_strength);
    if (shapes[k].aspect > 0) {
      aspects.push_back(shapes[k].aspect);
      sx.push_back(shapes[k].spread.x);
      sy.push_back(shapes[k].spread.y);
      sz.push_back(shapes[k].spread.z);
    }
  }
  std::size_t on_boundary = 0;
  for (const auto b : boundary) on_boundary += b;
  return {{"grains", g},
          {"particles", p.size()},
          {"bonds", sp.bonds.size()},
          {"grain_bonds", map.grain_bonds},
          {"cement_bonds", map.cement_bonds},
          {"boundary_particle_fraction",
           p.size() ? static_cast<double>(on_boundary) / static_cast<double>(p.size()) : 0.0},
          {"particles_per_grain", Stats(sizes)},
          {"aspect_ratio", Stats(aspects)},
          {"shaped_grains", aspects.size()},
          {"mean_spread_m", {MeanOf(sx), MeanOf(sy), MeanOf(sz)}},
          {"grain_tensile_strength_Pa", Stats(strengths)},
          {"porosity", sp.porosity},
          {"generation_time_s", seconds}};
}

// grains.png: the section shaded by each grain's mean tensile strength, boundaries marked; and
// grains.vtu with the strengths and the boundary flags.
void WriteGrainPictures(const Specimen& sp, const std::vector<std::uint8_t>& boundary,
                        const core::OutputFolder& out) {
  const GrainMap& map = *sp.grains;
  const Particles& p = sp.particles;
  std::vector<double> shade(p.size()), strengths;
  for (std::size_t k = 0; k < p.size(); ++k)
    shade[k] = map.grains[static_cast<std::size_t>(p.grain[k])].mean.tensile_strength;
  for (const Grain& g : map.grains) strengths.push_back(g.mean.tensile_strength);
  std::vector<double> shade_mpa(shade);
  for (double& v : shade_mpa) v *= 1e-6;
  core::ParticleMap m = Section(p, shade_mpa, BoundaryParticles(map, p, sp.bonds, true));
  const auto [lo, hi] = std::minmax_element(strengths.begin(), strengths.end());
  m.min = *lo * 1e-6;
  m.max = *hi > *lo ? *hi * 1e-6 : m.min + 1;
  m.map = core::ColourMap::kGrey;
  m.title = fmt::format("{} grains, {} particles; yellow: boundaries", map.grains.size(), p.size());
  m.label = "sigma_c (MPa)";
  core::WriteParticleMap(m, out.File("grains.png"));
  std::vector<double> boundary_field(boundary.begin(), boundary.end());
  core::WriteFileAtomic(out.File("grains.vtu"), ParticlesVtu(p, std::vector<double>(p.size(), 0.0),
                                                             {{"grain_tensile_strength", shade},
                                                              {"grain_boundary", boundary_field}}));
}

}  // namespace

GrainsOutcome DrawGrains(const SceneConfig& config, const core::OutputFolder& out) {
  RequireGrains(config);
  const auto t0 = std::chrono::steady_clock::now();
  const Specimen sp = BuildSpecimen(config, PackingMemory::kDoNotKeep);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const GrainMap& map = *sp.grains;
  const std::vector<GrainShape> shapes = MeasureGrains(map, sp.particles, sp.one_layer);
  const std::vector<std::uint8_t> boundary = BoundaryParticles(map, sp.particles, sp.bonds);
  WriteGrainTable(map, shapes, out.File("grains.csv"));
  const nlohmann::json results = GrainResults(sp, shapes, boundary, seconds);
  WriteGrainPictures(sp, boundary, out);
  core::WriteSummary(out, "dem grains", results, core::ConfigToJson(config));
  // The means of the statistics (Stats sums as MeanOf does; none: 0).
  const auto mean = [&results](const char* key) {
    const nlohmann::json& stats = results[key];
    return stats.is_null() ? 0.0 : stats["mean"].get<double>();
  };
  return GrainsOutcome{results,
                       sp.particles.size(),
                       map.grains.size(),
                       mean("particles_per_grain"),
                       mean("aspect_ratio"),
                       map.grain_bonds,
                       map.cement_bonds,
                       seconds};
}

}  // namespace rocklab::dem
