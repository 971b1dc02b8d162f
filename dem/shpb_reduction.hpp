// The reduction of a virtual Split-Hopkinson scene by the code that reduces a measured test.
#pragma once

#include <filesystem>

#include "dem/config.hpp"
#include "shpb/config.hpp"

namespace rocklab::dem {

// The shpb config that reads the scene's gauge record written as CSV to `signals_file`
// (columns time_s, incident, transmitted; strains, compression positive) with the scene's bars,
// gauge distances and specimen: 1-D bars, so no dispersion correction; a noise-free record,
// so its flat tops are the striker's and no recorder range (clip_level 1, a strain of one).
shpb::ShpbConfig ShpbReduction(const SceneConfig& config,
                               const std::filesystem::path& signals_file);

// The leading comment of the shpb.toml that `rocklab dem run` writes from ShpbReduction.
inline constexpr const char* kShpbReductionHeader =
    "Reduce the virtual Split-Hopkinson test written by `rocklab dem run` (1-D bars: no "
    "dispersion;\n"
    "a noise-free record: its flat tops are the striker's, not a recorder's range).";

}  // namespace rocklab::dem
