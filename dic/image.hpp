// Grey-level frames at their full bit depth.
//
// Frames are kept as float grey levels exactly as recorded: a 12-bit frame stored in 16-bit
// words keeps values 0..4095, nothing is rescaled to 8 bits. LoadImage reads 8- and 16-bit
// PNG/TIFF/BMP through OpenCV (colour frames become grey by the ITU-R BT.601 weights) and
// reports unreadable files as InputError.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rocklab::dic {

struct Image {
  int width = 0;
  int height = 0;
  int bit_depth = 8;          // bits per sample of the file (8 or 16)
  std::vector<float> pixels;  // row-major, width * height
  float at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  float& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

// Frames beyond this many pixels (16384 x 16384) are refused before decoding.
inline constexpr std::uint64_t kMaxFramePixels = 16384ull * 16384ull;

Image LoadImage(const std::filesystem::path& path);

// A multi-page TIFF (every page at its depth) or a video (through OpenCV's FFmpeg backend:
// 8-bit frames) as a frame sequence; InputError when missing, unreadable or shorter than two
// frames, or when a page differs in size or depth from the first.
std::vector<Image> LoadSequenceFile(const std::filesystem::path& path);

// The grey level a file of `bit_depth` (8 or 16) stores for value v: rounded, clamped to
// 0..255 or 0..65535.
double StoredLevel(float v, int bit_depth);

// Writes an image as 8- or 16-bit PNG (values rounded and clamped to the depth's range).
void SaveImage(const Image& image, const std::filesystem::path& path);

}  // namespace rocklab::dic
