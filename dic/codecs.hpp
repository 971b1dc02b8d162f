// OpenCV's readers of image files and videos, loaded when a sequence is first read. They live in
// libopencv_imgcodecs and libopencv_videoio, which bring some 220 libraries (FFmpeg, GDAL, GDCM,
// OpenEXR, ...) with them: linked into the rocklab executable, they cost every process 52 MB of
// resident pages and 0.15 s of start-up, a DEM or SHPB run included. So they are built into a
// module of their own (librocklab_codecs.so, dic/codecs_module.cpp) that the DIC loads at its
// first read.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rocklab::dic {

// The module's table (OpenCV's calls, each catching cv::Exception).
struct Codecs {
  // cv::imread(name, IMREAD_UNCHANGED); false with `error` set where OpenCV threw (an empty `m`
  // and true: a file OpenCV could not read).
  bool (*read)(const std::string& name, cv::Mat& m, std::string& error);
  // cv::imreadmulti(name, pages, IMREAD_UNCHANGED); false where it failed or threw.
  bool (*read_pages)(const std::string& name, std::vector<cv::Mat>& pages);
  // Each frame of the video in turn to `each`; false where OpenCV cannot open it.
  bool (*read_video)(const std::string& name, const std::function<void(const cv::Mat&)>& each);
};

// The name the module exports its table under (extern "C").
inline constexpr const char* kCodecsSymbol = "rocklab_dic_codecs";

// The module, loaded once (thread-safe): from $ROCKLAB_CODECS where set, else beside the binary
// that holds this code (the Python package), else where `cmake --install` puts it relative to
// that binary (BINDIR/../LIBDIR/rocklab), else from the build tree.
// RuntimeFailure naming every place tried when none loads.
const Codecs& TheCodecs();

// The places TheCodecs tries, in order.
std::vector<std::string> CodecsPlaces();

// The module's table from the first of `places` that loads; RuntimeFailure naming each place with
// why it did not (no such file, dlopen's reason, no table in it).
const Codecs* LoadCodecs(const std::vector<std::string>& places);

}  // namespace rocklab::dic
