// Packings and platens (issue 5).
#include "dem/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/engine.hpp"

namespace rocklab::dem {
namespace {

constexpr double kR = 0.5e-3;

// The hcp disc: every sphere wholly inside, none overlapping, the count that the lattice gives
// (layers d sqrt(2/3) apart, each a triangular lattice of 1 / (d^2 sqrt(3)/2) points per area,
// over the disc of radius R - r open to centres) within 5 %, twelve bonded neighbours inside.
TEST(Packing, HcpDiscFillsTheDiscWithoutOverlap) {
  const double D = 40 * kR, t = 12 * kR;
  const Particles p = HcpDisc(D, t, kR, 2650);
  const double d = 2 * kR;
  const double layers = 2 * std::floor((0.5 * t - kR) / (d * std::sqrt(2.0 / 3.0)) + 1e-9) + 1;
  const double expected = layers * std::numbers::pi * (0.5 * D - kR) * (0.5 * D - kR) / (d * d * std::sqrt(0.75));
  EXPECT_NEAR(static_cast<double>(p.size()), expected, 0.05 * expected);
  for (std::size_t q = 0; q < p.size(); ++q) {
    const Vec3& x = p.position[q];
    EXPECT_LE(std::hypot(x.x, x.y), 0.5 * D - kR + 1e-12);
    EXPECT_LE(std::abs(x.z), 0.5 * t - kR + 1e-12);
  }
  const std::vector<Bond> bonds = BondNeighbours(p, BondProperties{1e13, 4e12, 1e7, 2e7, 1.0}, 0.0);
  std::vector<int> degree(p.size(), 0);
  for (const Bond& b : bonds) {
    EXPECT_NEAR(Norm(p.position[b.j] - p.position[b.i]), d, 1e-9 * d);
    ++degree[b.i];
    ++degree[b.j];
  }
  int interior = 0;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const Vec3& x = p.position[q];
    if (std::hypot(x.x, x.y) < 0.5 * D - 4 * kR && std::abs(x.z) < 0.5 * t - 3 * kR) {
      EXPECT_EQ(degree[q], 12);
      ++interior;
    }
  }
  EXPECT_GT(interior, 50);
  // No pair closer than a diameter: the bond search with a tiny range finds only touching pairs.
  const std::vector<Bond> near = BondNeighbours(p, BondProperties{1e13, 4e12, 1e7, 2e7, 1.0}, 0.5);
  for (const Bond& b : near) EXPECT_GE(Norm(p.position[b.j] - p.position[b.i]), d * (1 - 1e-9));
}

TEST(Packing, HcpCylinderAlongY) {
  const double D = 20 * kR, L = 40 * kR;
  const Particles p = HcpCylinder(D, L, kR, 2650);
  const double d = 2 * kR;
  const double expected = std::sqrt(2.0) / (d * d * d) * std::numbers::pi * (0.5 * D - kR) * (0.5 * D - kR) * (L - 2 * kR);
  EXPECT_NEAR(static_cast<double>(p.size()), expected, 0.08 * expected);
  for (std::size_t q = 0; q < p.size(); ++q) {
    EXPECT_LE(std::hypot(p.position[q].x, p.position[q].z), 0.5 * D - kR + 1e-12);
    EXPECT_LE(std::abs(p.position[q].y), 0.5 * L - kR + 1e-12);
  }
}

// A platen moving at v into a held sphere: the wall force is kn times the overlap, v t.
TEST(Walls, PlatenForceAndWork) {
  Particles p;
  p.Add({0, 0, 0}, kR, 2650);
  p.flags[0] = kFixed;  // held: the overlap is exactly the wall's travel
  ContactProperties c;
  c.normal_stiffness = 1e6;
  c.shear_stiffness = 4e5;
  c.friction = 0.3;
  EngineOptions o;
  o.contacts = false;
  Engine e(p, {}, c, o);
  const double v = 0.01;
  const std::size_t top = e.AddWall(Wall{{0, kR, 0}, {0, -1, 0}, {0, -v, 0}, 0.3});
  e.SetTimeStep(1e-7);
  e.Run(1000);
  const double travel = v * 1e-7 * 999;  // the force is read before the last move
  EXPECT_NEAR(e.WallForce(top), c.normal_stiffness * travel, 1e-6 * c.normal_stiffness * travel);
  EXPECT_NEAR(e.particles().force[0].y, -c.normal_stiffness * travel, 1e-6 * c.normal_stiffness * travel);
}

// A free sphere thrown at a fixed wall bounces back with its speed (no damping), and the energy
// book balances through the contact. At 0.05 of the critical step (about 125 steps a contact):
// the leapfrog's error on a contact that switches on between steps falls as dt^2 (measured
// 0.7 % of the energy at the default 0.5).
TEST(Walls, ElasticBounceConservesEnergy) {
  Particles p;
  p.Add({0, 0, 0}, kR, 2650);
  p.velocity[0] = {0, 0.1, 0};
  ContactProperties c;
  c.normal_stiffness = 1e5;
  c.shear_stiffness = 4e4;
  EngineOptions o;
  o.contacts = false;
  o.safety_factor = 0.05;
  Engine e(p, {}, c, o);
  e.AddWall(Wall{{0, 1.1 * kR, 0}, {0, -1, 0}, {0, 0, 0}, 0.0});
  const double e0 = e.energies().kinetic;
  // Until well after the bounce: back at the start, moving away.
  for (int s = 0; s < 1000000 && !(e.particles().velocity[0].y < 0 && e.particles().position[0].y < 0); ++s) e.Step();
  EXPECT_NEAR(e.particles().velocity[0].y, -0.1, 1e-3);
  EXPECT_NEAR(e.energies().kinetic, e0, 1e-3 * e0);
  EXPECT_NEAR(e.energies().Balance(), e0, 1e-3 * e0);
}

}  // namespace
}  // namespace rocklab::dem
