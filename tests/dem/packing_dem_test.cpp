// The random packing's DEM stage (dem/packing_dem.hpp): its spring law and leapfrog, the walls'
// push, and the same packing on any number of threads (issue 24).
#include "dem/packing_dem.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "dem/packing.hpp"

namespace rocklab::dem {
namespace {

Domain Block(double half) {
  Domain d;
  d.region = Region::kBlock;
  d.box = {half, half, half};
  return d;
}

// Two unit masses on a unit spring while they overlap: the relative coordinate oscillates at
// omega = sqrt(2) (reduced mass 1/2), so undamped they part after half its period with the
// relative speed omega x the first overlap (the spring's energy, 1/2 k d0^2, given to
// 1/2 mu v^2). The leapfrog at step h runs at the discrete frequency (2 / h) asin(omega h / 2),
// 0.5 % off omega at h = 0.25; its energy error is of order (omega h)^2 / 8 = 1.6 % within a
// contact: the speed within 2 %. Equal and opposite forces keep the centre of mass still.
TEST(SpringPacking, TwoSpheresPartWithTheSpringsEnergy) {
  const double r = 1e-3, d0 = 1e-5;
  SpringPacking dem(Block(1.0), {{-r + 0.5 * d0, 0, 0}, {r - 0.5 * d0, 0, 0}}, {r, r}, 1.0, 0.5 * r,
                    0.0);
  for (int s = 0; s < 40; ++s) dem.Step();  // half a period is pi / sqrt(2) / 0.25 = 8.9 steps
  const Vec3 a = dem.position()[0], b = dem.position()[1];
  EXPECT_NEAR(a.x + b.x, 0.0, 1e-18);
  EXPECT_EQ(a.y, 0.0);
  EXPECT_EQ(b.z, 0.0);
  const double kinetic = dem.Stats().kinetic;  // 1/2 (v^2 + v^2) with v = v_rel / 2
  const double v_rel = 2 * std::sqrt(kinetic);
  EXPECT_NEAR(v_rel, std::sqrt(2.0) * d0, 0.02 * std::sqrt(2.0) * d0);
  EXPECT_EQ(dem.Stats().touching, 0u);
}

// The step is 0.25 while the springs a sphere can carry allow it: at size ratio 3 a sphere of
// radius 3 touches at most 2 / (1 - cos t) = 62.98 of radius 1 (sin t = 1 / 4), 65.98 springs
// with three walls, so the step is the leapfrog's limit 2 / sqrt(2 x 65.98) = 0.1741.
TEST(SpringPacking, TheStepFollowsTheSpringsASphereCanCarry) {
  EXPECT_EQ(
      SpringPacking(Block(1.0), {{0, 0, 0}, {1, 0, 0}}, {1e-3, 1.5e-3}, 1.0, 1e-4, 0.3).time_step(),
      0.25);
  const SpringPacking wide(Block(1.0), {{0, 0, 0}, {1, 0, 0}}, {1e-3, 3e-3}, 1.0, 1e-4, 0.3);
  const double cos_t = std::sqrt(15.0) / 4;
  EXPECT_NEAR(wide.time_step(), 2 / std::sqrt(2 * (2 / (1 - cos_t) + 3)), 1e-15);
  EXPECT_NEAR(wide.time_step(), 0.1741, 1e-4);
}

// The walls' push is the depth along each normal: the disc's round wall along the radius, its
// faces along the axis. Two spheres stacked between the faces, pressed by both and by each
// other, come to rest under local damping where the unit springs balance: at z = +-a the faces'
// depth a + r - h equals the pair's overlap 2 r - 2 a, so a = (r + h) / 3.
TEST(SpringPacking, WallsPushAlongTheirNormals) {
  Domain disc;
  disc.region = Region::kDisc;
  disc.radius = 10e-3;
  disc.half = 2e-3;
  const double r = 1e-3;
  double depth2 = 0;
  const Vec3 push = disc.Push({6e-3, 8e-3, 1.5e-3}, r, depth2);  // 1 mm out radially, 0.5 face
  EXPECT_NEAR(push.x, -0.6e-3, 1e-15);
  EXPECT_NEAR(push.y, -0.8e-3, 1e-15);
  EXPECT_NEAR(push.z, -0.5e-3, 1e-15);
  EXPECT_NEAR(depth2, 1e-6 + 0.25e-6, 1e-18);
  disc.half = 1.8 * r;
  SpringPacking dem(disc, {{3e-3, 0, -0.9 * r}, {3e-3, 0, 0.9 * r}}, {r, r}, 1.0, 0.5 * r, 0.7);
  for (int s = 0; s < 2000; ++s) dem.Step();
  const double a = (r + disc.half) / 3;
  EXPECT_NEAR(dem.position()[0].z, -a, 1e-12);
  EXPECT_NEAR(dem.position()[1].z, a, 1e-12);
  EXPECT_EQ(dem.position()[0].x, 3e-3);
  EXPECT_EQ(dem.position()[1].y, 0.0);
}

// A sphere's sum runs over its own neighbours in their order, whatever the thread: the disc
// (above the serial threshold of 2,048 spheres) packs to the same bits on one and two threads.
// The packing's neighbour list (eight candidates at a time with AVX-512) holds every pair that
// overlaps: its statistics count the touching pairs and sum their squared overlaps as a check of
// all n (n - 1) / 2 pairs does, for 3,000 spheres of radii 0.5-1.5 mm at random in a 40 mm box
// (about 1.6 overlaps a sphere, the grid's last cells among them), at two skins.
TEST(SpringPacking, TheNeighbourListHoldsEveryOverlappingPair) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> at(-0.02, 0.02), radius(0.5e-3, 1.5e-3);
  std::vector<Vec3> x(3000);
  std::vector<double> r(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = {at(rng), at(rng), at(rng)};
    r[k] = radius(rng);
  }
  std::size_t touching = 0;
  double overlap2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double overlap = r[i] + r[j] - Norm(x[j] - x[i]);
      if (overlap > 0) {
        ++touching;
        overlap2 += overlap * overlap;
      }
    }
  }
  ASSERT_GT(touching, 1000u);
  for (const double skin : {0.05e-3, 0.5e-3}) {
    SpringPacking dem(Block(0.03), x, r, 1.0, skin, 0.3);
    const SpringStats st = dem.Stats();
    EXPECT_EQ(st.touching, touching) << "skin " << skin;
    EXPECT_NEAR(st.overlap2, overlap2, 1e-12 * overlap2) << "skin " << skin;
  }
}

TEST(SpringPacking, TheSamePackingOnOneAndTwoThreads) {
  RandomPackingOptions o;
  o.size = {12e-3, 6e-3, 0};
  o.mean_radius = 0.3e-3;
  o.size_ratio = 1.5;
  o.porosity = 0.4;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Particles one = RandomPacking(o);
  omp_set_num_threads(2);
  const Particles two = RandomPacking(o);
  omp_set_num_threads(threads);
  ASSERT_GT(one.size(), 2048u);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(one.position[k].x, two.position[k].x) << k;
    ASSERT_EQ(one.position[k].z, two.position[k].z) << k;
    ASSERT_EQ(one.radius[k], two.radius[k]) << k;
  }
}

// The fast schedule (200 growth steps, relaxation to an rms overlap) against the schedule it
// replaced (dem/packing.cpp at 11ffaf0: the engine's contacts, 2,000 growth steps and up to
// 6,000 relaxation steps), on a cylinder D 8 mm x L 16 mm of 1,731 spheres (mean radius 0.4 mm,
// size ratio 1.5), seeds 1-3. That build read, to a contact number of 5 (the scenes' default):
// porosity 0.4192, 0.4168, 0.4229 (mean 0.4196) and 5.255, 5.265, 5.146 bonds a sphere within
// 1 % of the smaller radius (mean 5.222); to a porosity of 0.40: 0.4082, 0.4089, 0.4078 (its
// shrink took 0.45 % of the radii) and 5.534, 5.489, 5.386 contacts a sphere (mean 5.470).
// Held: the means within 0.005 in porosity and 3 % in bonds and contacts, and the porosity
// target within 0.005.
TEST(RandomPacking, TheFastScheduleReachesThePackingOfTheSlowOne) {
  RandomPackingOptions o;
  o.region = Region::kCylinder;
  o.size = {8e-3, 16e-3, 0};
  o.mean_radius = 0.4e-3;
  o.size_ratio = 1.5;
  o.porosity = 0.4;
  double jammed_porosity = 0, bonds = 0, porosity = 0, contacts = 0;
  for (const std::uint64_t seed : {1, 2, 3}) {
    o.seed = seed;
    PackingReport report;
    o.contact_number = 5.0;
    const Particles p = RandomPacking(o, &report);
    jammed_porosity += report.porosity / 3;
    const auto n = static_cast<double>(p.size());
    bonds += 2.0 *
             static_cast<double>(BondNeighbours(p, BondProperties{1, 1, 1, 1, 1}, 0.01).size()) /
             n / 3;
    o.contact_number = 0;
    RandomPacking(o, &report);
    porosity += report.porosity / 3;
    contacts += report.contact_number / 3;
  }
  EXPECT_NEAR(jammed_porosity, 0.4196, 0.005);
  EXPECT_NEAR(bonds, 5.222, 0.03 * 5.222);
  EXPECT_NEAR(porosity, 0.40, 0.005);
  EXPECT_NEAR(contacts, 5.470, 0.03 * 5.470);
}

}  // namespace
}  // namespace rocklab::dem
