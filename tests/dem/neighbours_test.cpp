// The cell grid against brute force: every pair of spheres whose surfaces are closer than the
// skin, found by checking all n (n - 1) / 2 pairs, is the list the grid builds, no more and no
// fewer, for radii spread over a factor of four, clusters, and spheres far outside the rest; the
// pairs a build leaves out; the single-precision snapshot that tells when it goes stale.
#include "dem/neighbours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "dem/engine.hpp"
#include "dem/particles.hpp"

namespace rocklab::dem {
namespace {

std::vector<std::pair<std::uint32_t, std::uint32_t>> BruteForce(const Particles& p, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = p.position[j] - p.position[i];
      const double gap = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) - p.radius[i] - p.radius[j];
      if (gap < skin)
        out.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  }
  return out;
}

TEST(NeighbourList, SameAsBruteForce) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> box(0.0, 0.02), radius(0.00025, 0.001);
  for (int trial = 0; trial < 4; ++trial) {
    Particles p;
    for (int k = 0; k < 1500; ++k) p.Add({box(rng), box(rng), 0.25 * box(rng)}, radius(rng), 2600);
    for (int k = 0; k < 40; ++k)
      p.Add({0.03 + 0.1 * box(rng), box(rng), box(rng)}, radius(rng),
            2600);                         // a sparse far cluster
    p.Add({-0.5, 0.0, 0.0}, 0.001, 2600);  // one far away
    const double skin = 0.0002 * (trial + 1);
    NeighbourList list(skin);
    list.Build(p);
    const auto expected = BruteForce(p, skin);
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(list.pairs(), expected)
        << "skin " << skin << ": " << list.pairs().size() << " pairs against " << expected.size();
    EXPECT_FALSE(list.Stale(p));
    // Moving one sphere by more than half the skin makes the list stale; less does not.
    p.position[7].x += 0.4 * skin;
    EXPECT_FALSE(list.Stale(p));
    p.position[7].x += 0.2 * skin;
    EXPECT_TRUE(list.Stale(p));
  }
}

// A snapshot in single precision reads a sphere's move at most error() off the true one (each
// coordinate rounds by at most 2^-24 of the largest magnitude: the bound of IEEE rounding to
// nearest), and calls a move beyond a limit whenever the true move may be: here spheres at rest
// (true move 0) and moved by a known distance, in a 20 mm specimen away from the origin.
TEST(PositionSnapshot, ReadsMovesWithinItsRoundingBound) {
  std::mt19937_64 rng(20261226);
  std::uniform_real_distribution<double> box(0.01, 0.03);
  std::vector<Vec3> x(2000);
  for (Vec3& q : x) q = {box(rng), -box(rng), box(rng)};
  PositionSnapshot snap;
  snap.Take(x);
  ASSERT_EQ(snap.size(), x.size());
  EXPECT_GT(snap.error(), 0.0);
  EXPECT_LT(snap.error(), 1e-8);  // sqrt(3) 2^-24 x 0.03 m = 3.1e-9 m
  const double step = 1e-6;
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_LE(std::sqrt(Moved2(x[k], snap.data()[k])), snap.error());
    const Vec3 moved{x[k].x + step, x[k].y, x[k].z};
    EXPECT_NEAR(std::sqrt(Moved2(moved, snap.data()[k])), step, snap.error());
  }
  // A read move of the limit less the bound is within it; any more may not be.
  const double limit = 5e-6, safe = limit - snap.error();
  EXPECT_FALSE(snap.Beyond(safe * safe, limit));
  EXPECT_TRUE(snap.Beyond(safe * safe * (1 + 1e-9), limit));
}

// A build that leaves out a sorted set of pairs (as the engine leaves out its bonds) lists
// brute force's pairs but those, in the same order (every third left out); pairs it leaves out
// that are not near (each fifth's first sphere with the last one) change nothing.
TEST(NeighbourList, LeavesOutTheGivenPairs) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> box(0.0, 0.01), radius(0.0003, 0.0006);
  Particles p;
  for (int k = 0; k < 800; ++k) p.Add({box(rng), box(rng), box(rng)}, radius(rng), 2600);
  const double skin = 0.0003;
  const auto all = BruteForce(p, skin);
  const auto far = static_cast<std::uint32_t>(p.size() - 1);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> left, kept;
  for (std::size_t q = 0; q < all.size(); ++q) {
    (q % 3 == 0 ? left : kept).push_back(all[q]);
    const std::pair far_pair{all[q].first, far};  // absent from the list anyway
    if (q % 5 == 0 && all[q].second < far &&
        std::find(all.begin(), all.end(), far_pair) == all.end())
      left.push_back(far_pair);
  }
  // A set sorted by pair, as the engine's bonds are.
  std::sort(left.begin(), left.end());
  left.erase(std::unique(left.begin(), left.end()), left.end());
  std::vector<std::uint32_t> si, sj;
  for (const auto& [i, j] : left) {
    si.push_back(i);
    sj.push_back(j);
  }
  NeighbourList list(skin);
  list.Build(p, SortedPairs{si.data(), sj.data(), si.size()});
  ASSERT_GT(kept.size(), 100u);
  EXPECT_EQ(list.pairs(), kept);
}

// The engine finds a pair and a wall that close from many skins away: the integration's pass
// tracks how far the spheres have moved since the list was built and the walls searched (no scan
// of its own), and must rebuild in time. Head-on, frictionless, undamped, equal masses: the two
// spheres exchange their velocities; a sphere against a fixed wall comes back at its speed
// (elastic impacts; the contact begins and ends within a step, an error of the order of the step
// over the impact's time, under 1 % at half the critical step, 2 % held). Missed, a sphere
// passes through at its speed.
TEST(NeighbourList, TheEngineRebuildsAsTheSpheresMove) {
  constexpr double kR = 1e-3, kV = 0.5;
  ContactProperties contact;
  contact.normal_stiffness = 1e5;
  contact.friction = 0.0;
  Particles p;
  p.Add({0, 0, 0}, kR, 2600);
  p.Add({6 * kR, 0, 0}, kR, 2600);  // a gap of 4 R: 40 skins of R / 10
  p.Add({0, 10 * kR, 0}, kR, 2600);
  p.velocity[0] = {kV, 0, 0};
  p.velocity[2] = {0, kV, 0};
  EngineOptions o;
  o.check_energy = false;
  o.safety_factor = 0.5;
  Engine e(std::move(p), {}, contact, o);
  e.AddWall(Wall{{0, 15 * kR, 0}, {0, -1, 0}, {0, 0, 0}, 0.0});  // 4 R beyond sphere 2
  // 4 R at 0.5 m/s is 8 ms; the impacts last pi sqrt(m / (2 k)) and pi sqrt(m / k), under 1 ms.
  const auto steps = static_cast<std::uint64_t>(0.012 / e.time_step());
  e.Run(steps);
  const Particles& q = e.particles();
  EXPECT_NEAR(q.velocity[0].x, 0.0, 0.02 * kV);
  EXPECT_NEAR(q.velocity[1].x, kV, 0.02 * kV);
  EXPECT_NEAR(q.velocity[2].y, -kV, 0.02 * kV);
}

}  // namespace
}  // namespace rocklab::dem
