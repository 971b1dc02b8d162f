// The random packing's DEM stage (dem/packing.cpp): spheres of one mass joined by frictionless
// linear springs where they overlap and pushed back by the specimen's walls, under local
// damping, their radii a common factor of their targets.
//
// Only the geometry the packing reaches matters, so the units are the packing's own: unit
// masses and spring stiffnesses (a force is an overlap in metres). Equal masses give every
// sphere the same time scale: the small spheres do not set the step and the large ones do not
// lag. Stability: for unit masses joined by unit springs the squared frequencies are at most 2 z
// (the block Gershgorin bound on the stiffness matrix, z the most springs a sphere carries), so
// the leapfrog is stable below 2 / sqrt(2 z). A sphere of radius R touches at most
// 2 / (1 - cos t) spheres of radius r, sin t = r / (R + r) (the caps they hide on it), so with
// its three walls z <= 27 at size ratio 1.5 and 66 at 3: the step is 0.25, or that limit where
// it is smaller.
//
// A step is one pass over the spheres: each sums its own springs over its neighbours (a full
// list in compressed rows: every pair twice, so that no two spheres write one force), reading the
// positions of the step before and writing the next ones to a second buffer; in parallel over
// the spheres with OpenMP, and the same to the bit on any number of threads (each sphere's sum
// runs in its own neighbour order; the statistics are summed over fixed blocks in order). The
// neighbours are every pair whose surfaces are within the skin, rebuilt once the spheres' moves
// and growth since the last build could have closed it.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/neighbours.hpp"
#include "dem/packing_domain.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

struct SpringStats {
  double kinetic = 0;         // sum of |v|^2 / 2
  double overlap2 = 0;        // sum over the overlapping pairs of the squared overlap
  std::size_t touching = 0;   // pairs that overlap
  double RmsOverlap() const;  // m; 0 with none touching
};

class SpringPacking {
 public:
  // Spheres at `position` whose radii are `scale` x `target` (m); skin (m), the reach of the
  // neighbour list beyond contact; damping, the local damping coefficient.
  SpringPacking(const Domain& domain, std::vector<Vec3> position, std::vector<double> target,
                double scale, double skin, double damping);
  // The radii become scale x their targets (growing by at most the skin before a rebuild).
  void Scale(double scale);
  void Step();
  // At the present positions and radii (rebuilding the list first if it is stale).
  SpringStats Stats();
  const std::vector<Vec3>& position() const { return x_; }

  double time_step() const { return dt_; }
  static constexpr double kTimeStep = 0.25;  // the most

 private:
  void Build();
  void NearRow(const CellGrid& grid, std::size_t a, IndexRun& row) const;
  bool Stale() const { return built_.empty() || 2 * (moved_ + grown_) > skin_; }

  Domain domain_;
  std::vector<Vec3> x_, next_, v_, built_;
  std::vector<double> target_;
  double rmax_ = 0, dt_ = kTimeStep, scale_, skin_, damping_;
  double moved_ = 0, grown_ = 0;  // since the last build: the largest move, the radii's growth
  std::vector<std::uint32_t> start_, neighbours_;  // compressed rows of the full list
  std::vector<std::vector<std::uint32_t>> rows_;   // each thread's rows while building
};

}  // namespace rocklab::dem
