#include "dem/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "dem/packing.hpp"

namespace rocklab::dem {

SceneResult RunScene(const SceneConfig& c, core::Progress& progress) {
  const bool disc = c.scene.kind == SceneKind::kBdt;
  const SpecimenOptions& s = c.specimen;
  Particles particles = disc ? HcpDisc(s.diameter, s.thickness, s.particle_radius, s.density)
                             : HcpCylinder(s.diameter, s.length, s.particle_radius, s.density);
  if (particles.size() == 0) {
    throw core::InputError(core::Error{core::Location{{}, 0, 0, "specimen"},
                                       "no sphere of particle_radius fits in the specimen",
                                       "a diameter and a thickness (bdt) or length (uct) of at least 2 particle_radius"});
  }
  BondProperties bp{c.bond.normal_stiffness, c.bond.shear_stiffness, c.bond.tensile_strength, c.bond.shear_strength,
                    c.bond.radius_multiplier};
  std::vector<Bond> bonds = BondNeighbours(particles, bp, c.bond.interlocking_range);
  ContactProperties cp{c.contact.normal_stiffness, c.contact.normal_stiffness / c.contact.stiffness_ratio, c.contact.friction,
                       c.contact.viscous_damping};
  EngineOptions eo;
  eo.local_damping = c.contact.damping;
  eo.safety_factor = c.time.safety_factor;
  SceneResult r;
  r.particles = particles.size();
  r.bonds = bonds.size();
  // The platens touch the outermost spheres along y.
  double top = -1e300, bottom = 1e300;
  for (std::size_t q = 0; q < particles.size(); ++q) {
    top = std::max(top, particles.position[q].y + particles.radius[q]);
    bottom = std::min(bottom, particles.position[q].y - particles.radius[q]);
  }
  Engine engine(std::move(particles), std::move(bonds), cp, eo);
  const double half = 0.5 * c.loading.platen_velocity;
  const std::size_t upper = engine.AddWall(Wall{{0, top, 0}, {0, -1, 0}, {0, -half, 0}, c.loading.platen_friction});
  const std::size_t lower = engine.AddWall(Wall{{0, bottom, 0}, {0, 1, 0}, {0, half, 0}, c.loading.platen_friction});
  r.time_step = engine.time_step();
  const double gauge = disc ? s.diameter : s.length;
  const double area = disc ? std::numbers::pi * s.diameter * s.thickness / 2.0 : std::numbers::pi * s.diameter * s.diameter / 4.0;
  const auto max_steps = static_cast<std::uint64_t>(std::ceil(c.loading.max_strain * gauge / c.loading.platen_velocity / r.time_step));
  progress.Start(disc ? "dem bdt" : "dem uct", max_steps);
  double peak_force = 0.0;
  std::size_t tension = 0, shear = 0, seen = 0;
  while (engine.steps() < max_steps) {
    engine.Step();
    const auto& breaks = engine.breaks();
    for (; seen < breaks.size(); ++seen) (breaks[seen].mode == BreakMode::kTension ? tension : shear)++;
    const double force = 0.5 * (engine.WallForce(upper) + engine.WallForce(lower));
    if (force > peak_force) {
      peak_force = force;
      r.strain_at_peak = engine.time() * c.loading.platen_velocity / gauge;
    }
    const bool stop = peak_force > 0 && force < c.loading.stop_fraction * peak_force && tension + shear > 0;
    if (engine.steps() % static_cast<std::uint64_t>(c.output.history_every) == 0 || stop) {
      HistoryRow h;
      h.time = engine.time();
      h.displacement = engine.time() * c.loading.platen_velocity;
      h.force = force;
      h.stress = force / area;
      h.strain = h.displacement / gauge;
      h.broken_tension = tension;
      h.broken_shear = shear;
      h.energies = engine.energies();
      r.history.push_back(h);
      progress.Advance(static_cast<std::uint64_t>(c.output.history_every));
    }
    if (stop) {
      r.stop_rule = true;
      break;
    }
  }
  progress.Finish();
  r.peak_stress = peak_force / area;
  r.steps = engine.steps();
  r.breaks = engine.breaks();
  return r;
}

}  // namespace rocklab::dem
