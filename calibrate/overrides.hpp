// Any key of a scene file as a calibration parameter: the scene's TOML document with some keys
// set to numbers ("weibull.tensile_strength.scale" = 8e6; missing tables are created). The text
// goes to the scene's own reader, so a key the scene does not know is refused there with the
// nearest valid name.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rocklab::calibrate {

using Overrides = std::vector<std::pair<std::string, double>>;

// The TOML text of `scene` (a file) with `values` set. InputError for an unreadable file or a
// key that runs into a value that is not a table ("bond.normal_stiffness.x").
std::string OverrideScene(const std::filesystem::path& scene, const Overrides& values);

}  // namespace rocklab::calibrate
