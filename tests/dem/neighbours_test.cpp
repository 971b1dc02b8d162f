// The cell grid against brute force: every pair of spheres whose surfaces are closer than the
// skin, found by checking all n (n - 1) / 2 pairs, is the list the grid builds, no more and no
// fewer, for radii spread over a factor of four, clusters, and spheres far outside the rest.
#include "dem/neighbours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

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

}  // namespace
}  // namespace rocklab::dem
