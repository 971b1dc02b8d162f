// One frame's matching against the current reference (used by dic::Track): every point from its
// previous warp, then reliability-guided propagation from the best-correlated matches (and from
// seeds where nothing reaches), then the consistency rounds that re-match or reject the matches
// their neighbours contradict.
#pragma once

#include <cstdint>
#include <vector>

#include "dic/config.hpp"
#include "dic/icgn.hpp"
#include "dic/tracker.hpp"

namespace rocklab::dic {

// What a frame's matching reads: the reference and the target, the grid and its trackable points.
struct FrameInputs {
  const ReferenceFrame& ref;
  const Image& ref_image;  // prefiltered, for the seeds' integer search
  const Image& target;     // prefiltered
  const Interpolator& spline;
  const IcgnOptions& icgn;
  const CorrelationOptions& co;
  int threads = 1;
  const TrackResult& grid;                     // cols, rows, x, y, origin and step
  const std::vector<std::uint8_t>& trackable;  // per point: in the ROI, ok and not lost
};

// The frame's per-point work: each point's subset centre in the reference (whole pixels), its
// match, whether it is matched (done) and whether a match was tried.
struct FrameMatch {
  std::vector<int> cx, cy;
  std::vector<IcgnResult> results;
  std::vector<std::uint8_t> done, tried;
};

// Matches every trackable point of the frame into m (m.cx, m.cy set; `warps` and `have` give
// each point's start from the frame before). Points that fail the consistency rounds end not
// done, with status kInconsistent.
void MatchFrame(const FrameInputs& in, const std::vector<Warp>& warps,
                const std::vector<std::uint8_t>& have, FrameMatch& m);

}  // namespace rocklab::dic
