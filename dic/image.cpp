#include "dic/image.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/png.hpp"
#include "dic/codecs.hpp"

namespace rocklab::dic {

namespace {

// An 8- or 16-bit, grey or colour matrix as a full-depth grey Image; `where` names it in errors.
Image FromMat(cv::Mat m, const std::string& where) {
  if (m.depth() != CV_8U && m.depth() != CV_16U) {
    throw core::InputError(core::Error{core::Location{where, 0, 0, {}},
                                       "frame with floating-point or signed samples",
                                       "8- or 16-bit unsigned samples"});
  }
  Image image;
  image.bit_depth = m.depth() == CV_8U ? 8 : 16;
  if (m.channels() == 3 || m.channels() == 4) {
    cv::Mat grey;
    cv::cvtColor(m, grey, m.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    m = grey;
  }
  cv::Mat f;
  m.convertTo(f, CV_32F);
  image.width = f.cols;
  image.height = f.rows;
  image.pixels.assign(f.begin<float>(), f.end<float>());
  return image;
}

std::uint32_t BigEndian32(const unsigned char* b) {
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) |
         std::uint32_t{b[3]};
}

// A PNG's or BMP's size from its header, before any decoding: refused past kMaxFramePixels, and
// when the file is too short to hold that many pixels even at deflate's best ratio (1032:1).
void CheckHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[32] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  if (in.gcount() < static_cast<std::streamsize>(sizeof h)) return;
  std::uint64_t w = 0, ht = 0, bytes_per_pixel = 1;
  bool png = false;
  if (std::memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0 && std::memcmp(h + 12, "IHDR", 4) == 0) {
    png = true;
    w = BigEndian32(h + 16);
    ht = BigEndian32(h + 20);
    constexpr int kChannels[7] = {1, 0, 3, 1, 2, 0, 4};
    const int colour = h[25] <= 6 ? kChannels[h[25]] : 1;
    bytes_per_pixel = static_cast<std::uint64_t>(std::max(1, colour)) *
                      static_cast<std::uint64_t>(std::max(1, h[24] / 8));
  } else if (h[0] == 'B' && h[1] == 'M') {
    w = static_cast<std::uint64_t>(std::abs(static_cast<std::int32_t>(
        h[18] | h[19] << 8 | h[20] << 16 | static_cast<std::uint32_t>(h[21]) << 24)));
    ht = static_cast<std::uint64_t>(std::abs(static_cast<std::int32_t>(
        h[22] | h[23] << 8 | h[24] << 16 | static_cast<std::uint32_t>(h[25]) << 24)));
  } else {
    return;
  }
  const std::string name = path.string();
  if (w == 0 || ht == 0 || w * ht > kMaxFramePixels) {
    throw core::InputError(core::Error{core::Location{name, 0, 0, {}},
                                       fmt::format("the image header claims {} x {} px", w, ht),
                                       fmt::format("a frame of 1 to {} pixels", kMaxFramePixels)});
  }
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  const std::uint64_t least = png ? w * ht * bytes_per_pixel / 1032 : w * ht;
  if (!ec && size < least) {
    throw core::InputError(core::Error{
        core::Location{name, 0, 0, {}},
        fmt::format("the image header claims {} x {} px, which no {}-byte file can hold", w, ht,
                    size),
        "a whole image file (this one is cut short or corrupt)"});
  }
}

}  // namespace

Image LoadImage(const std::filesystem::path& path) {
  const std::string name = path.string();
  core::CheckInputFile(path, "frame");
  CheckHeader(path);
  cv::Mat m;
  if (std::string error; !TheCodecs().read(name, m, error)) {
    throw core::InputError(core::Error{core::Location{name, 0, 0, {}},
                                       fmt::format("undecodable frame ({})", error),
                                       "an 8- or 16-bit PNG, TIFF or BMP image"});
  }
  if (m.empty()) {
    throw core::InputError(core::Error{core::Location{name, 0, 0, {}}, "unreadable frame",
                                       "an 8- or 16-bit PNG, TIFF or BMP image"});
  }
  return FromMat(m, name);
}

std::vector<Image> LoadSequenceFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) {
    throw core::InputError(core::Error{core::Location{name, 0, 0, "images.file"},
                                       "missing sequence file",
                                       "an existing multi-page TIFF or video"});
  }
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::vector<Image> frames;
  if (ext == ".tif" || ext == ".tiff") {
    std::vector<cv::Mat> pages;
    if (!TheCodecs().read_pages(name, pages) || pages.empty()) {
      throw core::InputError(core::Error{core::Location{name, 0, 0, "images.file"},
                                         "unreadable TIFF", "a multi-page 8- or 16-bit TIFF"});
    }
    for (std::size_t i = 0; i < pages.size(); ++i)
      frames.push_back(FromMat(pages[i], fmt::format("{} page {}", name, i)));
  } else {
    const auto each = [&](const cv::Mat& m) {
      frames.push_back(FromMat(m.clone(), fmt::format("{} frame {}", name, frames.size())));
    };
    if (!TheCodecs().read_video(name, each)) {
      throw core::InputError(
          core::Error{core::Location{name, 0, 0, "images.file"}, "unreadable video",
                      "a video OpenCV can decode (AVI, MP4, ...) or a multi-page TIFF"});
    }
  }
  if (frames.size() < 2) {
    throw core::InputError(core::Error{core::Location{name, 0, 0, "images.file"},
                                       fmt::format("{} frame(s) in the file", frames.size()),
                                       "a reference frame and at least one more"});
  }
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const Image& a = frames.front();
    const Image& b = frames[i];
    if (b.width != a.width || b.height != a.height || b.bit_depth != a.bit_depth) {
      throw core::InputError(core::Error{
          core::Location{name, 0, 0, "images.file"},
          fmt::format("frame {} of {}x{} px, {} bit", i, b.width, b.height, b.bit_depth),
          fmt::format("the size and depth of frame 0 ({}x{} px, {} bit)", a.width, a.height,
                      a.bit_depth)});
    }
  }
  return frames;
}

double StoredLevel(float v, int bit_depth) {
  return std::clamp(std::round(static_cast<double>(v)), 0.0, bit_depth == 16 ? 65535.0 : 255.0);
}

void SaveImage(const Image& image, const std::filesystem::path& path) {
  cv::Mat m(image.height, image.width, image.bit_depth == 16 ? CV_16UC1 : CV_8UC1);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double v = StoredLevel(image.at(x, y), image.bit_depth);
      if (image.bit_depth == 16) {
        m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(v);
      } else {
        m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(v);
      }
    }
  }
  const core::PngPicture p{m.data, m.cols, m.rows, 1, image.bit_depth == 16 ? 16 : 8, m.step[0]};
  core::WriteFileAtomic(path, core::EncodePng(p, core::PngCompression::kFast));
}

}  // namespace rocklab::dic
