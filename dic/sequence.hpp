// A frame sequence on disk: the files of a folder that match a pattern, in natural order
// (frame2 before frame10), all of one size and bit depth.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dic/config.hpp"
#include "dic/image.hpp"

namespace rocklab::dic {

// Shell-style match of `name` against `pattern` with * and ?.
bool WildcardMatch(std::string_view pattern, std::string_view name);
// a < b in natural order: digit runs compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b);

// The matching files, in natural order; InputError when the folder is missing or nothing matches.
std::vector<std::filesystem::path> ListFrames(const std::filesystem::path& folder,
                                              const std::string& pattern);

// Loads every frame; a frame that differs in size or bit depth from frame 0 is an InputError
// naming it.
std::vector<Image> LoadFrames(const std::vector<std::filesystem::path>& files);

// Frames and when each was taken.
struct Sequence {
  std::vector<Image> frames;
  std::vector<double> times;  // s on the gauge clock: time_of_first_frame + each frame's own time
  bool times_from_file =
      false;  // the file's own times (cine TimeOnly, OME-XML, ImageJ), not 1 / frame_rate
};

// The frames the [images] table names (a folder and pattern, or one file) with their times:
// the file's own when it has them (a frame_rate given too must agree with their median
// interval within 0.1 %), else frame k at k / frame_rate (from the config or a cine's SETUP).
// InputError when neither gives times.
Sequence LoadSequence(const ImagesOptions& images);

}  // namespace rocklab::dic
