// Issue 5 extremes: each runs stably or stops with a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "dem/packing.hpp"
#include "dem/plan.hpp"
#include "dem/scene.hpp"

namespace rocklab::dem {
namespace {

// The smoke scene of data_synthetic/dem/bdt at a third of its size: 1 layer, 13 spheres across.
SceneConfig Small() {
  SceneConfig c;
  c.scene.kind = SceneKind::kBdt;
  c.specimen.diameter = 0.0065;
  c.specimen.thickness = 0.001;
  c.specimen.particle_radius = 0.0005;
  c.contact.normal_stiffness = 1.2e7;
  c.bond.normal_stiffness = 1.5e13;
  c.bond.shear_stiffness = 6e12;
  c.bond.tensile_strength = 10e6;
  c.bond.shear_strength = 20e6;
  c.loading.platen_velocity = 0.2;
  c.loading.max_strain = 0.01;
  c.output.history_every = 10;
  return c;
}

// A finished run: finite history, a positive peak, and the energy book balanced to a few
// percent of what the platens put in (exact bookkeeping is Engine's test).
void ExpectStable(const SceneResult& r, const char* what) {
  ASSERT_FALSE(r.history.empty()) << what;
  for (const HistoryRow& h : r.history) {
    ASSERT_TRUE(std::isfinite(h.force) && std::isfinite(h.energies.kinetic)) << what;
  }
  const Energies& e = r.history.back().energies;
  EXPECT_GE(r.peak_stress, 0.0) << what;
  EXPECT_LT(std::abs(e.Balance()), 0.05 * std::max(e.boundary, 1e-12) + 1e-9) << what;
}

TEST(Extremes, EachRunsStablyOrStopsClearly) {
  core::NullProgress progress;
  const std::vector<std::pair<const char*, std::function<void(SceneConfig&)>>> cases = {
      {"zero damping", [](SceneConfig& c) { c.contact.damping = 0.0; }},
      {"zero friction",
       [](SceneConfig& c) {
         c.contact.friction = 0.0;
         c.loading.platen_friction = 0.0;
       }},
      {"very stiff bonds",
       [](SceneConfig& c) {
         c.bond.normal_stiffness = 1.5e16;
         c.bond.shear_stiffness = 6e15;
       }},
      {"very soft bonds",
       [](SceneConfig& c) {
         c.bond.normal_stiffness = 1.5e9;
         c.bond.shear_stiffness = 6e8;
       }},
      // 10 times the quasi-static limit (about 0.4 m/s here, dem/plan.hpp), a dozen wave crossings.
      {"fast loading", [](SceneConfig& c) { c.loading.platen_velocity = 3.0; }},
      {"zero strength",
       [](SceneConfig& c) {
         c.bond.tensile_strength = 0.0;
         c.bond.shear_strength = 0.0;
       }},
  };
  for (const auto& [what, change] : cases) {
    SceneConfig c = Small();
    change(c);
    try {
      ExpectStable(RunScene(c, progress), what);
    } catch (const core::NumericalError& e) {
      ADD_FAILURE() << what << ": "
                    << e.what();  // a blow-up would be a bug here: all are stable set-ups
    }
  }
}

// Issue 18, case 3: a loading over within a wave crossing (50 m/s: the platens reach max_strain
// in 0.8 of the 1.6 us a wave takes across this disc) ended after a few steps with a peak of 0;
// it is refused naming the loading key, and a fast loading that is still a test is reported as
// not quasi-static.
TEST(Extremes, ImpactLoadingIsRefusedAndFastLoadingReported) {
  core::NullProgress progress;
  SceneConfig c = Small();
  c.loading.platen_velocity = 50.0;
  try {
    RunScene(c, progress);
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.errors()[0].where.key, "loading.platen_velocity") << e.what();
  }
  c.loading.platen_velocity = 3.0;
  const SceneResult fast = RunScene(c, progress);
  EXPECT_FALSE(fast.quasi_static);
  EXPECT_GT(fast.strain_per_wave_crossing, kMaxStrainPerCrossing);
  c.loading.platen_velocity = 0.05;
  EXPECT_TRUE(PlanScene(c).quasi_static);
}

// Particles overlapping at the start (5 % of a diameter, no bonds) push apart: the start's
// spring energy is booked, the run stays finite and the energy only goes down (damping).
TEST(Extremes, ParticlesOverlappingAtTheStart) {
  Particles p;
  for (int z = 0; z < 4; ++z) {
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 4; ++x) p.Add({0.95e-3 * x, 0.95e-3 * y, 0.95e-3 * z}, 0.5e-3, 2650);
    }
  }
  ContactProperties c;
  c.normal_stiffness = 1e6;
  c.shear_stiffness = 4e5;
  EngineOptions o;
  o.local_damping = 0.3;
  Engine e(std::move(p), {}, c, o);
  const double start = e.energies().contact;
  EXPECT_GT(start, 0.0);
  e.Run(20000);
  const Energies& end = e.energies();
  EXPECT_TRUE(std::isfinite(end.kinetic));
  EXPECT_LT(end.kinetic + end.contact, start);
  EXPECT_NEAR(end.Balance(), start, 0.02 * start);
}

// A scene whose specimen holds no sphere is refused, naming the specimen.
TEST(Extremes, SpecimenWithoutSpheres) {
  SceneConfig c = Small();
  c.specimen.thickness = 0.0009;  // thinner than a sphere: the schema refuses it too
  core::NullProgress progress;
  EXPECT_THROW(RunScene(c, progress), core::InputError);
}

// One particle between the platens: no bond, nothing breaks, the platens squeeze it.
TEST(Extremes, OneParticle) {
  SceneConfig c = Small();
  c.specimen.diameter = 0.002;  // 2 radii: one sphere
  core::NullProgress progress;
  const SceneResult r = RunScene(c, progress);
  EXPECT_EQ(r.particles, 1u);
  EXPECT_EQ(r.bonds, 0u);
  EXPECT_GT(r.peak_stress, 0.0);
  EXPECT_FALSE(r.stop_rule);  // nothing breaks: the run ends at max_strain
}

// A bonded lattice at rest, far from the origin (coordinates near 1 m, spheres of 0.25 mm): its
// forces are round-off alone, and the energy they store (about 1e-25 J a bond) must not read as
// a growing energy (the budget is zero); a kick of 1 mm/s is a real energy and runs as well.
TEST(Extremes, StillAssemblyIsNotAnInstability) {
  Particles p = HcpDisc(0.02, 0.0005, 0.25e-3, 2650);
  for (Vec3& x : p.position) x += Vec3{1.0, -2.0, 0.0};
  std::vector<Bond> bonds = BondNeighbours(p, BondProperties{3e13, 1.2e13, 10e6, 20e6, 1.0}, 0.01);
  ASSERT_GT(bonds.size(), 3000u);
  const ContactProperties contact{6e6, 2.4e6, 0.5, 0.0};
  EngineOptions o;
  o.local_damping = 0.0;
  Engine still(p, bonds, contact, o);
  EXPECT_NO_THROW(still.Run(200));
  p.velocity[0] = {1e-3, 0, 0};
  Engine kicked(p, bonds, contact, o);
  EXPECT_NO_THROW(kicked.Run(200));
  EXPECT_GT(kicked.energies().kinetic + kicked.energies().bond, 0.0);
}

}  // namespace
}  // namespace rocklab::dem
