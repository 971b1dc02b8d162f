// Candidate contact pairs by a cell grid with a Verlet skin: every pair whose surfaces are
// closer than `skin` is listed; the list stays valid until some particle has moved more than
// half the skin since it was built (then no pair outside it can have come into contact).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "dem/particles.hpp"

namespace rocklab::dem {

class NeighbourList {
 public:
  explicit NeighbourList(double skin) : skin_(skin) {}
  // Whether the list must be rebuilt for the present positions.
  bool Stale(const Particles& p) const;
  // Rebuilds; the pairs (i < j) come out sorted.
  void Build(const Particles& p);
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs() const { return pairs_; }
  double skin() const { return skin_; }
  // Marks the list stale (the radii changed).
  void Invalidate() { built_at_.clear(); }
  // Gives back the pairs' memory once the caller has taken what it needs of them.
  void ReleasePairs() { std::vector<std::pair<std::uint32_t, std::uint32_t>>().swap(pairs_); }
  std::size_t MemoryBytes() const {
    return built_at_.capacity() * sizeof(Vec3) + pairs_.capacity() * sizeof(pairs_[0]);
  }

 private:
  double skin_;
  std::vector<Vec3> built_at_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
};

}  // namespace rocklab::dem
