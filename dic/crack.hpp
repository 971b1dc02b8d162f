// Crack onset from a tracked sequence.
//
// A crack shows in DIC in two ways: subsets that straddle it stop correlating (the pattern in
// them is torn apart), and neighbouring points on either side of it jump apart. For every
// frame a point is flagged when
//   - it correlated in the reference but has lost correlation (low ZNCC, no convergence, or
//     lost when the reference moved), or
//   - it still matches, but decorrelated: 1 - ZNCC above `decorrelation` times the frame's
//     median of 1 - ZNCC and above `min_decorrelation` (a torn pattern raises it by orders of
//     magnitude, to 0.03 at a 0.5 px opening on 12-bit frames; noise, strain and interpolation
//     spread it by a factor under 100 across an uncracked frame and keep it under 2e-4), or
//   - the displacement difference to a grid neighbour departs from the local median of the
//     same neighbour differences (over 11 x 5 pairs along the pair's direction) by more than
//     `jump` px in u or v: a continuous field, however strained, changes its neighbour
//     differences smoothly; a crack puts its opening into one or two of them. Both ends of
//     such a pair are flagged.
// The crack onset is the first frame in which the flagged points hold an 8-connected cluster
// whose extent reaches `min_length` px: a line of failed or jumping points, not scattered
// noise.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "dic/config.hpp"
#include "dic/tracker.hpp"

namespace rocklab::dic {

struct CrackResult {
  std::vector<std::uint8_t> flagged;  // F x N, frame-major
  std::optional<int> onset_frame;
  std::size_t onset_points = 0;  // flagged points in the onset cluster
  double onset_length = 0.0;     // px, extent of that cluster
  std::vector<double> longest;   // F: px, extent of the largest flagged cluster per frame
};

CrackResult DetectCrack(const TrackResult& track, const CrackDetectOptions& options);

}  // namespace rocklab::dic
