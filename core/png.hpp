// PNG encoding through libpng, for the pictures every module writes (plots, damage and grain
// maps, DIC frames). OpenCV's own encoder lives in libopencv_imgcodecs, which loads some 220
// libraries (GDAL, GDCM, OpenEXR, ...) into every process that links it: 52 MB of resident pages
// and 0.15 s of start-up for a run that only writes a PNG. The readers of image files and videos
// stay with OpenCV (dic/codecs.hpp loads them when a sequence is read).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rocklab::core {

// A picture in memory, rows top to bottom: `channels` 1 (grey), 3 (blue, green, red: OpenCV's
// order) or 4 (BGRA), samples of `bit_depth` 8 or 16 (16: native byte order), each row `stride`
// bytes apart.
struct PngPicture {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0, channels = 1, bit_depth = 8;
  std::size_t stride = 0;
};

// kFast: each row filtered by its left neighbour (Sub), zlib level 1 with run-length matches (image
// frames: quick to write, and byte for byte what OpenCV's encoder writes by default); kSmall: zlib
// level 9 with libpng's adaptive filters (figures).
enum class PngCompression { kFast, kSmall };

// The picture as the bytes of a PNG file. RuntimeFailure on a shape PNG cannot hold (no pixel,
// another channel count or depth) or a libpng error.
std::string EncodePng(const PngPicture& picture, PngCompression compression);

// A PNG file's pixels as 8-bit blue, green, red (OpenCV's order), rows top to bottom, packed; an
// alpha channel composed onto white, 16-bit samples rounded to 8.
struct BgrImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // 3 width height
};

// RuntimeFailure naming the file and libpng's reason where it is missing or not a PNG.
BgrImage ReadPngBgr(const std::filesystem::path& png);

}  // namespace rocklab::core
