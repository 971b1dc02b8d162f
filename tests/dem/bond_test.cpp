// The parallel bond and the engine against analytic answers (issue 5).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <tuple>

#include "core/error.hpp"
#include "dem/bond/parallel_bond.hpp"
#include "dem/engine.hpp"

namespace rocklab::dem {
namespace {

constexpr double kR = 1e-3;        // m, particle radius
constexpr double kDensity = 2650;  // kg/m^3
constexpr double kKn = 1.5e13;     // Pa/m: E = 30 GPa over the 2 mm between centres
constexpr double kKs = 0.6e13;     // Pa/m

BondProperties Properties(double sigma_c = 20e6, double tau_c = 40e6) {
  BondProperties p;
  p.normal_stiffness = kKn;
  p.shear_stiffness = kKs;
  p.tensile_strength = sigma_c;
  p.shear_strength = tau_c;
  p.radius_multiplier = 1.0;
  return p;
}

// Two touching spheres along x, both with prescribed motion (fixed), one bond, no contacts:
// the bond sees exactly the relative motion given.
struct Pair {
  Engine engine;
  explicit Pair(const BondProperties& props)
      : engine(Make(props), {Bond::Make(0, 1, kR, kR, props)}, ContactProperties{}, Options()) {
    engine.SetTimeStep(1e-9);
  }
  static Particles Make(const BondProperties&) {
    Particles p;
    p.Add({0, 0, 0}, kR, kDensity);
    p.Add({2 * kR, 0, 0}, kR, kDensity);
    p.flags[0] = p.flags[1] = kFixed;
    return p;
  }
  static EngineOptions Options() {
    EngineOptions o;
    o.contacts = false;
    return o;
  }
};

// Steps until the bond breaks (or max_steps); returns the step count.
int StepsToBreak(Engine& e, int max_steps) {
  for (int s = 1; s <= max_steps; ++s) {
    e.Step();
    if (e.bond_mode(0) != BreakMode::kNone) return s;
  }
  return -1;
}

// Tension: j pulled away at v, so after s steps the stretch is v s dt and (4.6) gives
// Fn = -kn A v s dt, the force on j pointing back to i; (4.4) breaks it at kn stretch = sigma_c.
// The bond keeps kn and its radius in single precision: the stiffness laws hold to their
// rounding (6e-8 each, the area twice), hence 5e-7.
TEST(ParallelBond, TensionStiffnessAndBreak) {
  const BondProperties props = Properties();
  Pair pair(props);
  Engine& e = pair.engine;
  const double v = 0.1, dt = e.time_step(), area = std::numbers::pi * kR * kR;
  e.particles().velocity[1] = {v, 0, 0};
  e.Run(100);
  EXPECT_NEAR(e.particles().force[1].x, -kKn * area * v * 100 * dt,
              5e-7 * kKn * area * v * 100 * dt);
  EXPECT_NEAR(e.particles().force[0].x, kKn * area * v * 100 * dt,
              5e-7 * kKn * area * v * 100 * dt);
  const int expected = static_cast<int>(std::ceil(props.tensile_strength / (kKn * v * dt) - 1e-9));
  const int steps = 100 + StepsToBreak(e, 1000000);
  EXPECT_NEAR(steps, expected, 1);
  ASSERT_EQ(e.breaks().size(), 1u);
  EXPECT_EQ(e.breaks()[0].mode, BreakMode::kTension);
  EXPECT_NEAR(e.breaks()[0].stress, props.tensile_strength, kKn * v * dt * 1.01);
}

// Shear: j slides along y; Fs = -ks A v s dt on j; (4.5) breaks it at ks slide = tau_c.
TEST(ParallelBond, ShearStiffnessAndBreak) {
  const BondProperties props = Properties(1e9, 15e6);
  Pair pair(props);
  Engine& e = pair.engine;
  const double v = 0.1, dt = e.time_step(), area = std::numbers::pi * kR * kR;
  e.particles().velocity[1] = {0, v, 0};
  e.Run(100);
  // The normal turns by v t / 2R (5e-6 rad here): the shear force follows it to that order.
  EXPECT_NEAR(e.particles().force[1].y, -kKs * area * v * 100 * dt,
              1e-5 * kKs * area * v * 100 * dt);
  const int expected = static_cast<int>(std::ceil(props.shear_strength / (kKs * v * dt)));
  const int steps = 100 + StepsToBreak(e, 1000000);
  EXPECT_NEAR(steps, expected, 0.002 * expected);
  ASSERT_EQ(e.breaks().size(), 1u);
  EXPECT_EQ(e.breaks()[0].mode, BreakMode::kShear);
}

// Bending: the two spheres turn about z in opposite senses (no shear at the bond centre), the
// relative rotation 2 w t gives Ms = -kn I 2 w t; (4.4) breaks it at kn 2 w t R = sigma_c.
TEST(ParallelBond, BendingStiffnessAndBreak) {
  const BondProperties props = Properties(20e6, 1e12);
  Pair pair(props);
  Engine& e = pair.engine;
  const double w = 100.0, dt = e.time_step(), inertia = 0.25 * std::numbers::pi * std::pow(kR, 4);
  e.particles().angular_velocity[0] = {0, 0, -w};
  e.particles().angular_velocity[1] = {0, 0, w};
  e.Run(100);
  const double expect = -kKn * inertia * 2 * w * 100 * dt;
  EXPECT_NEAR(e.particles().moment[1].z, expect, 5e-7 * std::abs(expect));
  EXPECT_NEAR(e.particles().force[1].y, 0.0, 1e-12);
  const int expected =
      static_cast<int>(std::ceil(props.tensile_strength / (kKn * 2 * w * dt * kR)));
  const int steps = 100 + StepsToBreak(e, 1000000);
  EXPECT_NEAR(steps, expected, 1);
  EXPECT_EQ(e.breaks().at(0).mode, BreakMode::kTension);
}

// Twist: opposite spins about the bond axis; Mn = -ks J 2 w t; (4.5) breaks it at
// ks 2 w t R = tau_c.
TEST(ParallelBond, TwistStiffnessAndBreak) {
  const BondProperties props = Properties(1e12, 15e6);
  Pair pair(props);
  Engine& e = pair.engine;
  const double w = 100.0, dt = e.time_step(), polar = 0.5 * std::numbers::pi * std::pow(kR, 4);
  e.particles().angular_velocity[0] = {-w, 0, 0};
  e.particles().angular_velocity[1] = {w, 0, 0};
  e.Run(100);
  const double expect = -kKs * polar * 2 * w * 100 * dt;
  EXPECT_NEAR(e.particles().moment[1].x, expect, 5e-7 * std::abs(expect));
  const int expected = static_cast<int>(std::ceil(props.shear_strength / (kKs * 2 * w * dt * kR)));
  const int steps = 100 + StepsToBreak(e, 1000000);
  EXPECT_NEAR(steps, expected, 1);
  EXPECT_EQ(e.breaks().at(0).mode, BreakMode::kShear);
}

// A bonded chain of spheres (bonds only) carries a longitudinal wave at the lattice speed
// c = d sqrt(k / m), k = kn A, d = 2R: the first particle is driven at constant velocity, and
// the time at which particle q reaches half that velocity grows as q d / c.
TEST(Engine, ChainCarriesAWaveAtTheLatticeSpeed) {
  const BondProperties props = Properties(1e12, 1e12);
  Particles p;
  const int n = 120;
  std::vector<Bond> bonds;
  for (int q = 0; q < n; ++q) p.Add({2 * kR * q, 0, 0}, kR, kDensity);
  for (int q = 0; q + 1 < n; ++q)
    bonds.push_back(Bond::Make(static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(q + 1), kR,
                               kR, props));
  p.flags[0] = kFixed;
  const double v0 = 0.01;
  p.velocity[0] = {v0, 0, 0};
  EngineOptions o;
  o.contacts = false;
  o.safety_factor = 0.2;
  Engine e(std::move(p), std::move(bonds), ContactProperties{}, o);
  const double k = kKn * std::numbers::pi * kR * kR, m = e.particles().mass[1];
  const double c = 2 * kR * std::sqrt(k / m);
  std::vector<double> arrival(n, -1.0);
  while (arrival[90] < 0) {
    e.Step();
    for (int q = 1; q < n; ++q) {
      if (arrival[q] < 0 && e.particles().velocity[static_cast<std::size_t>(q)].x >= 0.5 * v0)
        arrival[q] = e.time();
    }
    ASSERT_LT(e.steps(), 2000000u);
  }
  const double speed = (60 * 2 * kR) / (arrival[90] - arrival[30]);
  EXPECT_NEAR(speed / c, 1.0, 0.03) << "lattice speed " << c << " m/s, measured " << speed;
}

// Undamped elastic vibration conserves energy: a bonded cluster with random velocities, bonds
// only, 1e5 steps at half the critical step. The leapfrog's energy oscillates within a step
// (O((w dt)^2)) but does not drift: the mean over the last 1000 steps equals the mean over the
// first 1000 to 1e-4 of the energy.
TEST(Engine, UndampedVibrationConservesEnergy) {
  const BondProperties props = Properties(1e12, 1e12);
  Particles p;
  std::vector<Bond> bonds;
  const int side = 3;
  for (int z = 0; z < side; ++z) {
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) p.Add({2 * kR * x, 2 * kR * y, 2 * kR * z}, kR, kDensity);
    }
  }
  const auto at = [side](int x, int y, int z) {
    return static_cast<std::uint32_t>((z * side + y) * side + x);
  };
  for (int z = 0; z < side; ++z) {
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        if (x + 1 < side) bonds.push_back(Bond::Make(at(x, y, z), at(x + 1, y, z), kR, kR, props));
        if (y + 1 < side) bonds.push_back(Bond::Make(at(x, y, z), at(x, y + 1, z), kR, kR, props));
        if (z + 1 < side) bonds.push_back(Bond::Make(at(x, y, z), at(x, y, z + 1), kR, kR, props));
      }
    }
  }
  // Deterministic "random" velocities of 1 mm/s with no net momentum.
  Vec3 mean;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double a = 0.7 * static_cast<double>(q) + 0.3, b = 1.3 * static_cast<double>(q) + 0.1;
    p.velocity[q] = {1e-3 * std::sin(a), 1e-3 * std::cos(b), 1e-3 * std::sin(a + b)};
    p.angular_velocity[q] = {std::cos(a), std::sin(b), std::cos(a - b)};
    mean += (1.0 / static_cast<double>(p.size())) * p.velocity[q];
  }
  for (auto& v : p.velocity) v -= mean;
  EngineOptions o;
  o.contacts = false;
  o.safety_factor = 0.5;
  Engine e(std::move(p), std::move(bonds), ContactProperties{}, o);
  const auto total = [&e] { return e.energies().kinetic + e.energies().bond; };
  double first = 0, last = 0;
  const int steps = 100000, window = 1000;
  for (int s = 0; s < steps; ++s) {
    e.Step();
    if (s < window) first += total() / window;
    if (s >= steps - window) last += total() / window;
  }
  EXPECT_GT(first, 0.0);
  EXPECT_LT(std::abs(last - first) / first, 1e-4);
  EXPECT_EQ(e.breaks().size(), 0u);
}

// A step above the critical one is refused; a safety factor that makes it so is caught while
// running, naming the step.
TEST(Engine, UnstableTimeStepRefusedOrCaught) {
  const BondProperties props = Properties(1e12, 1e12);
  Particles p;
  p.Add({0, 0, 0}, kR, kDensity);
  p.Add({2 * kR, 0, 0}, kR, kDensity);
  p.velocity[1] = {1e-3, 0, 0};
  EngineOptions o;
  o.contacts = false;
  Engine e(p, {Bond::Make(0, 1, kR, kR, props)}, ContactProperties{}, o);
  EXPECT_THROW(e.SetTimeStep(2.5 * e.CriticalTimeStep()), core::InputError);
  EXPECT_THROW(e.SetTimeStep(0.0), core::InputError);
  o.safety_factor = 3.0;  // past 2 sqrt(m / k): the central difference diverges
  Engine bad(p, {Bond::Make(0, 1, kR, kR, props)}, ContactProperties{}, o);
  try {
    bad.Run(10000);
    FAIL() << "an unstable step ran to the end";
  } catch (const core::NumericalError& err) {
    EXPECT_TRUE(err.context().step.has_value());
    EXPECT_NE(std::string(err.what()).find("not stable"), std::string::npos) << err.what();
  }
}

// A bonded pair's contact acts in its block of bonds when it alone touches: nine bonded pairs
// far apart (two blocks of eight), the fourth overlapping by delta, the rest with gaps, all at
// rest and bonded where they stand (no bond force). One step from rest, undamped: the fourth
// pair's spheres leave at -+ kc delta dt / m (the linear contact's force over the leapfrog's
// first half step), every other sphere stays at rest.
TEST(ParallelBond, ItsContactActsWhereItAloneTouchesInItsBlock) {
  constexpr int kPairs = 9, kTouching = 3;
  constexpr double kDelta = 1e-3 * kR;
  Particles p;
  std::vector<Bond> bonds;
  for (int q = 0; q < kPairs; ++q) {
    const double y = 10 * kR * q, d = q == kTouching ? 2 * kR - kDelta : 2.2 * kR;
    p.Add({0, y, 0}, kR, kDensity);
    p.Add({d, y, 0}, kR, kDensity);
    const auto i = static_cast<std::uint32_t>(2 * q);
    bonds.push_back(Bond::Make(i, i + 1, kR, kR, Properties()));
  }
  const double mass = p.mass[0];
  ContactProperties c;
  c.normal_stiffness = 1e6;
  c.shear_stiffness = 4e5;
  EngineOptions o;
  o.local_damping = 0.0;
  Engine e(std::move(p), std::move(bonds), c, o);
  const double dt = 1e-9;
  e.SetTimeStep(dt);
  e.Step();
  const double v = c.normal_stiffness * kDelta * dt / mass;
  for (int q = 0; q < kPairs; ++q) {
    const Vec3 vi = e.particles().velocity[2 * q], vj = e.particles().velocity[2 * q + 1];
    const double expected = q == kTouching ? v : 0.0;
    EXPECT_NEAR(vj.x, expected, 1e-9 * v) << "pair " << q;
    EXPECT_NEAR(vi.x, -expected, 1e-9 * v) << "pair " << q;
    EXPECT_EQ(vi.y, 0.0);
    EXPECT_EQ(vj.y, 0.0);
  }
}

// Each particle's force and moment are its bonds' loads and moments (dem/bond/law.hpp) summed in
// pair order, and each bond's output is where OutIndex puts it: a bonded cubic lattice of 216
// equal spheres (many blocks of bonds), random velocities, no contacts, 20 steps. Expected: the
// load on j is the bond's force rounded to single precision (no contact adds to it); with equal
// radii the arms a_i = a_j = d/2, so the moments on j and i differ by twice the couple and add
// to -d x L (d from i to j at the step's start, x - dt v); the sums as a scalar loop in pair order
// gives them (as i: -L and the moment on i, then as j: L and the moment on j), to the bit.
TEST(Engine, ParticleSumsReadEachBondsOutputInPairOrder) {
  constexpr int kSide = 6;
  Particles p;
  std::vector<Bond> bonds;
  const auto at = [](int x, int y, int z) {
    return static_cast<std::uint32_t>((z * kSide + y) * kSide + x);
  };
  for (int z = 0; z < kSide; ++z) {
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) p.Add({2 * kR * x, 2 * kR * y, 2 * kR * z}, kR, kDensity);
    }
  }
  for (int z = 0; z < kSide; ++z) {
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        if (x + 1 < kSide)
          bonds.push_back(Bond::Make(at(x, y, z), at(x + 1, y, z), kR, kR, Properties()));
        if (y + 1 < kSide)
          bonds.push_back(Bond::Make(at(x, y, z), at(x, y + 1, z), kR, kR, Properties()));
        if (z + 1 < kSide)
          bonds.push_back(Bond::Make(at(x, y, z), at(x, y, z + 1), kR, kR, Properties()));
      }
    }
  }
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double s = static_cast<double>(q);
    p.velocity[q] = {0.01 * std::sin(s), 0.01 * std::cos(1.7 * s), 0.01 * std::sin(2.3 * s)};
    p.angular_velocity[q] = {10 * std::cos(0.3 * s), 10 * std::sin(1.1 * s), 10 * std::cos(s)};
  }
  EngineOptions o;
  o.contacts = false;
  o.local_damping = 0.0;
  Engine e(std::move(p), std::move(bonds), ContactProperties{}, o);
  const double dt = 1e-9;
  e.SetTimeStep(dt);
  e.Run(20);
  const Particles& now = e.particles();
  const BondView v = e.bond_law().view();
  const auto out = [&v](std::size_t k, std::size_t c) { return double(v.out[v.Out(k, c)]); };
  const auto part = [&](std::size_t k, std::size_t c) {
    return Vec3{out(k, c), out(k, c + 1), out(k, c + 2)};
  };
  std::vector<Vec3> f(now.size()), m(now.size());
  ASSERT_GT(v.count, 8 * kLanes);
  for (std::size_t k = 0; k < v.count; ++k) {
    ASSERT_EQ(v.Mode(k), BreakMode::kNone);
    const BondRecord b = e.bond(k);
    const Vec3 load = part(k, 0), on_j = part(k, 3), on_i = part(k, 6);
    EXPECT_EQ(load.x, double(float(b.force.x)));
    EXPECT_EQ(load.y, double(float(b.force.y)));
    EXPECT_EQ(load.z, double(float(b.force.z)));
    const Vec3 d =
        (now.position[b.j] - dt * now.velocity[b.j]) - (now.position[b.i] - dt * now.velocity[b.i]);
    const Vec3 sum = -1.0 * Cross(d, load), diff = 2.0 * b.couple;
    const double scale = Norm(b.couple) + Norm(d) * Norm(load);
    EXPECT_LT(Norm(on_j + on_i - sum), 1e-6 * scale) << "bond " << k;
    EXPECT_LT(Norm(on_j - on_i - diff), 1e-6 * scale) << "bond " << k;
  }
  for (std::size_t k = 0; k < v.count; ++k) {  // as i, in pair order
    f[v.i[k]] -= part(k, 0);
    m[v.i[k]] += part(k, 6);
  }
  for (std::size_t k = 0; k < v.count; ++k) {  // then as j
    f[v.j[k]] += part(k, 0);
    m[v.j[k]] += part(k, 3);
  }
  for (std::size_t q = 0; q < now.size(); ++q) {
    EXPECT_EQ(now.force[q].x, f[q].x) << "particle " << q;
    EXPECT_EQ(now.force[q].y, f[q].y) << "particle " << q;
    EXPECT_EQ(now.force[q].z, f[q].z) << "particle " << q;
    EXPECT_EQ(now.moment[q].x, m[q].x) << "particle " << q;
    EXPECT_EQ(now.moment[q].y, m[q].y) << "particle " << q;
    EXPECT_EQ(now.moment[q].z, m[q].z) << "particle " << q;
  }
}

// The same assembly gives bit-identical results on 1 and 2 threads: a bonded block of 3,375
// spheres (large enough for the engine's threads: over 16,384 pairs and particles) with
// contacts, local damping and breaking bonds.
TEST(Engine, SameResultOnOneAndTwoThreads) {
  const auto run = [](int threads) {
    omp_set_num_threads(threads);
    Particles p;
    std::vector<Bond> bonds;
    const int side = 15;
    for (int z = 0; z < side; ++z) {
      for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x)
          p.Add({1.98 * kR * x, 1.98 * kR * y, 1.98 * kR * z}, kR, kDensity);
      }
    }
    const auto at = [side](int x, int y, int z) {
      return static_cast<std::uint32_t>((z * side + y) * side + x);
    };
    for (int z = 0; z < side; ++z) {
      for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
          const BondProperties weak = Properties(2e5, 4e5);
          if (x + 1 < side) bonds.push_back(Bond::Make(at(x, y, z), at(x + 1, y, z), kR, kR, weak));
          if (y + 1 < side) bonds.push_back(Bond::Make(at(x, y, z), at(x, y + 1, z), kR, kR, weak));
          if (z + 1 < side) bonds.push_back(Bond::Make(at(x, y, z), at(x, y, z + 1), kR, kR, weak));
        }
      }
    }
    for (std::size_t q = 0; q < p.size(); ++q) {
      const double s = static_cast<double>(q);
      p.velocity[q] = {0.05 * std::sin(s), 0.05 * std::cos(1.7 * s), 0.05 * std::sin(2.3 * s)};
    }
    ContactProperties c;
    c.normal_stiffness = kKn * std::numbers::pi * kR * kR;
    c.shear_stiffness = 0.4 * c.normal_stiffness;
    c.friction = 0.5;
    c.damping_ratio = 0.05;
    EngineOptions o;
    o.local_damping = 0.1;
    Engine e(std::move(p), std::move(bonds), c, o);
    try {
      e.Run(300);
    } catch (const std::exception& err) {
      ADD_FAILURE() << err.what();
    }
    omp_set_num_threads(2);
    return std::tuple{e.particles().position, e.breaks().size(), e.energies().broken};
  };
  const auto [one, one_breaks, one_lost] = run(1);
  const auto [two, two_breaks, two_lost] = run(2);
  EXPECT_GT(one_breaks, 0u);  // bonds did break
  EXPECT_EQ(one_breaks, two_breaks);
  // The energy the breaks took: summed by the bonds' chunks in chunk order on any threads.
  EXPECT_GT(one_lost, 0.0);
  EXPECT_EQ(one_lost, two_lost);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t q = 0; q < one.size(); ++q) {
    EXPECT_EQ(one[q].x, two[q].x);
    EXPECT_EQ(one[q].y, two[q].y);
    EXPECT_EQ(one[q].z, two[q].z);
  }
}

}  // namespace
}  // namespace rocklab::dem
