// `rocklab dic track` and `rocklab synth speckle`.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/app_context.hpp"
#include "core/output_folder.hpp"
#include "core/progress.hpp"
#include "dic/config.hpp"
#include "dic/crack.hpp"
#include "dic/image.hpp"
#include "dic/sequence.hpp"
#include "dic/synth_config.hpp"
#include "dic/tracker.hpp"

namespace rocklab::apps {

void RegisterDic(CLI::App& app, AppContext& context);

// What `rocklab dic track` computes: the fields, the crack onset and its summary results.
struct TrackOutcome {
  dic::TrackResult track;
  dic::CrackResult crack;
  nlohmann::json results;
};

// Tracks the frames and writes fields.h5, gauges.csv, summary.json and the overlays into `out`
// (not committed), as `rocklab dic track` does.
TrackOutcome TrackInto(const dic::DicConfig& config, const dic::Sequence& sequence, const core::OutputFolder& out,
                       core::Progress& progress);

// Renders `c`'s frames into out/frames/frame_NNNN.png (and, with `truth_fields`, the true
// displacement of every pixel into out/truth.h5): frame f shows the field at fraction scale[f]
// of its full size and a crack opening[f] px wide. Returns the crack line's ends [y0, y1] (px).
std::array<double, 2> RenderSpeckle(const dic::SpeckleSynthConfig& c, const std::vector<double>& scale,
                                    const std::vector<double>& opening, const core::OutputFolder& out, bool truth_fields = true);

// The dic.toml that tracks what RenderSpeckle wrote (a circle ROI over the disc or the image).
std::string SpeckleTrackToml(const dic::SpeckleSynthConfig& c);
void RegisterSynthSpeckle(CLI::App& synth, AppContext& context);

}  // namespace rocklab::apps
