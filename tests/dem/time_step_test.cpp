// The critical time step (dem/sphere_stiffness.hpp, Engine::CriticalTimeStep) against one
// sphere's analytic frequencies and against the largest frequency of a packed, bonded specimen
// found independently: by power iteration on the loads the bond law itself computes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/engine.hpp"
#include "dem/packing.hpp"
#include "dem/sphere_stiffness.hpp"

namespace rocklab::dem::time_step_test {
namespace {

constexpr double kM = 2.0, kR = 1e-3, kI = 0.4 * kM * kR * kR, kK = 1e6;

// A spring to a wall along n: w^2 = kn / m; a shear spring at the surface moves the contact
// point by u + r theta, so w^2 = ks (1 / m + r^2 / I) = 3.5 ks / m for a solid sphere; the same
// in any direction (the block is rotated, not changed).
TEST(SphereStiffness, OneSpringOnASphere) {
  const SphereInertia s{kM, kI, kR};
  const Vec3 slant = (1.0 / std::sqrt(14.0)) * Vec3{1, 2, 3};
  for (const Vec3& n : {Vec3{1, 0, 0}, slant}) {
    SphereStiffness normal, shear;
    normal.AddPair(n, s, nullptr, {kK, 0, 0, 0});
    shear.AddPair(n, s, nullptr, {0, kK, 0, 0});
    EXPECT_NEAR(normal.LargestRate2(kM, kI), kK / kM, 1e-12 * kK / kM);
    EXPECT_NEAR(shear.LargestRate2(kM, kI), 3.5 * kK / kM, 1e-12 * kK / kM);
  }
  // Three springs along the axes hold the sphere as one along each: k / m.
  SphereStiffness axes;
  for (const Vec3& n : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}})
    axes.AddPair(n, s, nullptr, {kK, 0, 0, 0});
  EXPECT_NEAR(axes.LargestRate2(kM, kI), kK / kM, 1e-12 * kK / kM);
  // Any direction bounds every one: max(kn, 2 ks) / m on translation, 2 ks r^2 / I on rotation.
  SphereStiffness any;
  any.AddAnyDirection(s, nullptr, {kK, kK, 0, 0});
  EXPECT_NEAR(any.LargestRate2(kM, kI), 2 * kK / (0.4 * kM), 1e-12 * kK / kM);
}

// Two free equal spheres on a normal spring: the axial mode's w^2 = 2 k / m, which Gershgorin's
// bound (k / m on the diagonal, k / m off it) meets exactly.
TEST(SphereStiffness, TwoFreeSpheresMeetTheBound) {
  const SphereInertia s{kM, kI, kR};
  SphereStiffness k;
  k.AddPair({0, 0, 1}, s, &s, {kK, 0, 0, 0});
  EXPECT_NEAR(k.LargestRate2(kM, kI), 2 * kK / kM, 1e-12 * kK / kM);
}

struct Packed {
  Particles particles;
  std::vector<Bond> bonds;
};

// About 400 spheres of a 3-D disc, bonded to half the smaller radius.
Packed Specimen() {
  RandomPackingOptions o;
  o.size = {8e-3, 8e-3, 4e-3};
  o.mean_radius = 0.4e-3;
  o.size_ratio = 1.5;
  o.seed = 3;
  Packed p{RandomPacking(o), {}};
  p.bonds = BondNeighbours(p.particles, BondProperties{1.5e13, 6e12, 1e9, 1e9, 1.0}, 0.5);
  return p;
}

EngineOptions BondsOnly() {
  EngineOptions o;
  o.contacts = false;
  o.local_damping = 0;
  o.check_energy = false;  // the velocities are set after the engine books its start
  return o;
}

// K y in mass-scaled coordinates: one step from rest with the velocities eps D^-1/2 y, whose
// loads are the incremental bond law's -K v dt (eps small enough that no bond breaks and the
// frames do not turn).
constexpr double kEps = 1e-9;

std::vector<double> Apply(const Packed& s, const std::vector<double>& y) {
  Engine e(s.particles, s.bonds, ContactProperties{}, BondsOnly());
  Particles& p = e.particles();
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double su = kEps / std::sqrt(p.mass[k]), st = kEps / std::sqrt(p.inertia[k]);
    p.velocity[k] = {su * y[6 * k], su * y[6 * k + 1], su * y[6 * k + 2]};
    p.angular_velocity[k] = {st * y[6 * k + 3], st * y[6 * k + 4], st * y[6 * k + 5]};
  }
  const double dt = e.time_step();
  e.Step();
  std::vector<double> z(6 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const double su = -1 / (kEps * dt * std::sqrt(p.mass[k])),
                 st = -1 / (kEps * dt * std::sqrt(p.inertia[k]));
    const Vec3 f = p.force[k], m = p.moment[k];
    const double row[6] = {su * f.x, su * f.y, su * f.z, st * m.x, st * m.y, st * m.z};
    for (int c = 0; c < 6; ++c) z[6 * k + c] = row[c];
  }
  return z;
}

// The specimen's largest w^2 by power iteration (a Rayleigh quotient: at most the true one), and
// the engine's step at most 2 / w of it: central differences stay stable at the whole critical
// step (time.safety_factor 1). The bound is also no looser than Gershgorin's theorem makes it
// on such a packing: within 2.5 x of the true w^2 (the old per-sphere sqrt(m / sum k) took the
// steps 1.43 x smaller on the 6.6k disc).
TEST(CriticalTimeStep, BoundsThePackingsLargestFrequency) {
  const Packed s = Specimen();
  ASSERT_GT(s.particles.size(), 200u);
  const Engine engine(s.particles, s.bonds, ContactProperties{}, BondsOnly());
  std::vector<double> y(6 * s.particles.size());
  for (std::size_t q = 0; q < y.size(); ++q) y[q] = std::sin(1.0 + 7.3 * static_cast<double>(q));
  double rate2 = 0;
  for (int it = 0; it < 150; ++it) {
    const std::vector<double> z = Apply(s, y);
    double yz = 0, yy = 0, zz = 0;
    for (std::size_t q = 0; q < y.size(); ++q) {
      yz += y[q] * z[q];
      yy += y[q] * y[q];
      zz += z[q] * z[q];
    }
    rate2 = yz / yy;
    for (std::size_t q = 0; q < y.size(); ++q) y[q] = z[q] / std::sqrt(zz);
  }
  const double critical = 2 / std::sqrt(rate2);
  EXPECT_LE(engine.CriticalTimeStep(), critical);
  EXPECT_GT(engine.CriticalTimeStep(), critical / std::sqrt(2.5));
}

}  // namespace
}  // namespace rocklab::dem::time_step_test
