// The synthetic speckle sequence as a library call: what `rocklab synth speckle` writes (frames,
// truth.h5, the dic.toml that tracks them, the truth in summary.json), and the pieces the
// virtual experiment reuses.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/output_folder.hpp"
#include "dic/config.hpp"
#include "dic/synth_config.hpp"

namespace rocklab::dic {

// Renders `c`'s frames into out/frames/frame_NNNN.png (and, with `truth_fields`, the true
// displacement of every pixel into out/truth.h5): frame f shows the field at fraction scale[f]
// of its full size and a crack opening[f] px wide. Returns the crack line's ends [y0, y1] (px).
std::array<double, 2> RenderSpeckle(const SpeckleSynthConfig& c, const std::vector<double>& scale,
                                    const std::vector<double>& opening,
                                    const core::OutputFolder& out, bool truth_fields = true);

// The track config of what RenderSpeckle wrote: the frames folder, the camera's frame rate and a
// circle ROI over the disc (0.85 of its radius) or the image (0.4 of its shorter side).
DicConfig TrackingConfig(const SpeckleSynthConfig& c);

// The dic.toml of a TrackingConfig (with any gauges and output choices added to it): the ROI's
// shape and the subset's radius and step written out, as the keys a user adjusts first.
std::string TrackingToml(const DicConfig& config);

// The whole `rocklab synth speckle` output into `out` (not committed): frames with the field
// growing linearly from 0 to its full size, truth.h5, dic.toml and summary.json.
void WriteSpeckleSequence(const SpeckleSynthConfig& c, const core::OutputFolder& out);

}  // namespace rocklab::dic
