#include "dic/cine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "dic/bytes.hpp"

namespace rocklab::dic {

namespace {

static_assert(std::endian::native == std::endian::little, "cine files are little-endian");

constexpr std::size_t kHeader = 44, kBitmap = 40, kSetup = 5800;  // SETUP's length, >= 0x163C
constexpr std::uint16_t kTimeOnly = 1002;

[[noreturn]] void Bad(const std::filesystem::path& path, std::string what, std::string expected) {
  throw core::InputError(core::Error{core::Location{path.string(), 0, 0, "images.file"},
                                     std::move(what), std::move(expected)});
}

class Bytes {
 public:
  Bytes(const std::filesystem::path& path, std::string data)
      : path_(path), data_(std::move(data)) {}
  template <class T>
  T Get(std::size_t at) const {
    if (at + sizeof(T) > data_.size()) {
      Bad(path_,
          fmt::format("the file ends at byte {}, before a field at byte {}", data_.size(), at),
          "a whole .cine file");
    }
    T v;
    std::memcpy(&v, data_.data() + at, sizeof(T));
    return v;
  }
  std::size_t size() const { return data_.size(); }
  const char* at(std::size_t offset) const { return data_.data() + offset; }

 private:
  const std::filesystem::path& path_;
  std::string data_;
};

// Each image's time from the TimeOnly block among the tagged blocks between SETUP (which ends at
// `from`) and the image offsets (at `to`), from the first image's; none when there is no block.
std::vector<double> FrameTimes(const Bytes& b, std::size_t from, std::size_t to,
                               std::uint32_t count) {
  std::vector<double> times;
  for (std::size_t at = from; at + 8 <= to;) {
    const auto size = b.Get<std::uint32_t>(at);
    if (size < 8) break;
    if (b.Get<std::uint16_t>(at + 4) == kTimeOnly && size >= 8 + 8ull * count) {
      double first = 0.0;
      for (std::uint32_t i = 0; i < count; ++i) {
        const double t = b.Get<std::uint32_t>(at + 8 + 8 * i + 4) +
                         b.Get<std::uint32_t>(at + 8 + 8 * i) / 4294967296.0;
        if (i == 0) first = t;
        times.push_back(t - first);
      }
    }
    at += size;
  }
  return times;
}

}  // namespace

CineMovie ReadCine(const std::filesystem::path& path) {
  const Bytes b(path, core::ReadInputFile(path, "Phantom .cine file"));
  if (b.size() < kHeader || b.Get<std::uint16_t>(0) != 0x4943)
    Bad(path, "no \"CI\" at the start", "a Phantom .cine file");
  const auto compression = b.Get<std::uint16_t>(4);
  const auto count = b.Get<std::uint32_t>(20);
  const std::size_t off_bitmap = b.Get<std::uint32_t>(24), off_setup = b.Get<std::uint32_t>(28),
                    off_images = b.Get<std::uint32_t>(32);
  if (compression != 0)
    Bad(path, fmt::format("compression {} (colour or JPEG)", compression),
        "an uncompressed grey cine (compression 0)");
  const auto width = b.Get<std::int32_t>(off_bitmap + 4),
             height = b.Get<std::int32_t>(off_bitmap + 8);
  const auto bits = b.Get<std::uint16_t>(off_bitmap + 14);
  const auto bitmap_compression = b.Get<std::uint32_t>(off_bitmap + 16);
  if (bits != 8 && bits != 16)
    Bad(path, fmt::format("{} bits a pixel", bits), "8- or 16-bit grey images (colour is refused)");
  if (bitmap_compression != 0)
    Bad(path, fmt::format("bitmap compression {:#x} (packed pixels)", bitmap_compression),
        "unpacked 8- or 16-bit pixels");
  const int rows = height < 0 ? -height : height;
  if (width <= 0 || rows <= 0 ||
      static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(rows) > kMaxFramePixels) {
    Bad(path, fmt::format("images of {} x {} px", width, height), "a frame size the camera writes");
  }
  if (b.Get<std::uint16_t>(off_setup + 140) != 0x5453)
    Bad(path, "no \"TS\" in the SETUP block", "a SETUP block of cine version 1");
  const std::size_t setup_length = b.Get<std::uint16_t>(off_setup + 142);
  const bool flip = b.Get<std::uint32_t>(off_setup + 760) != 0;
  CineMovie movie;
  movie.frame_rate = b.Get<std::uint32_t>(off_setup + 768);
  movie.real_bits = static_cast<int>(b.Get<std::uint32_t>(off_setup + 896));
  movie.times = FrameTimes(b, off_setup + setup_length, off_images, count);
  const std::size_t row_bytes = static_cast<std::size_t>(width) * (bits / 8);
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto offset = static_cast<std::size_t>(b.Get<std::int64_t>(off_images + 8 * i));
    const std::size_t annotation = b.Get<std::uint32_t>(offset);
    const std::size_t image_size = b.Get<std::uint32_t>(offset + annotation - 4);
    const std::size_t pixels = offset + annotation;
    if (image_size < row_bytes * static_cast<std::size_t>(rows) ||
        pixels + row_bytes * static_cast<std::size_t>(rows) > b.size()) {
      Bad(path,
          fmt::format("image {} is cut short ({} bytes of {})", i, image_size,
                      row_bytes * static_cast<std::size_t>(rows)),
          "a whole .cine file (was the copy cut?)");
    }
    Image frame;
    frame.width = width;
    frame.height = rows;
    frame.bit_depth = bits;
    frame.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(rows));
    const bool bottom_up = height > 0 && !flip;
    for (int y = 0; y < rows; ++y) {
      const char* row =
          b.at(pixels + row_bytes * static_cast<std::size_t>(bottom_up ? rows - 1 - y : y));
      for (int x = 0; x < width; ++x) {
        std::uint16_t v = 0;
        if (bits == 8) {
          v = static_cast<unsigned char>(row[x]);
        } else {
          std::memcpy(&v, row + 2 * x, 2);
        }
        frame.at(x, y) = static_cast<float>(v);
      }
    }
    movie.frames.push_back(std::move(frame));
  }
  return movie;
}

void WriteCine(const std::filesystem::path& path, const std::vector<Image>& frames,
               double frame_rate, int real_bits) {
  const Image& first = frames.front();
  const auto count = static_cast<std::uint32_t>(frames.size());
  const std::size_t off_bitmap = kHeader, off_setup = kHeader + kBitmap;
  const std::size_t tagged = off_setup + kSetup, time_block = 8 + 8ull * count;
  const std::size_t off_images = tagged + time_block;
  std::string b;
  PutAt<std::uint16_t>(b, 0, 0x4943);
  PutAt<std::uint16_t>(b, 2, static_cast<std::uint16_t>(kHeader));
  PutAt<std::uint16_t>(b, 4, 0);
  PutAt<std::uint16_t>(b, 6, 1);
  PutAt<std::uint32_t>(b, 12, count);
  PutAt<std::uint32_t>(b, 20, count);
  PutAt<std::uint32_t>(b, 24, static_cast<std::uint32_t>(off_bitmap));
  PutAt<std::uint32_t>(b, 28, static_cast<std::uint32_t>(off_setup));
  PutAt<std::uint32_t>(b, 32, static_cast<std::uint32_t>(off_images));
  const int bytes = first.bit_depth == 16 ? 2 : 1;
  PutAt<std::uint32_t>(b, off_bitmap, kBitmap);
  PutAt<std::int32_t>(b, off_bitmap + 4, first.width);
  PutAt<std::int32_t>(b, off_bitmap + 8, first.height);  // positive: bottom-up rows
  PutAt<std::uint16_t>(b, off_bitmap + 12, 1);
  PutAt<std::uint16_t>(b, off_bitmap + 14, static_cast<std::uint16_t>(8 * bytes));
  PutAt<std::uint32_t>(b, off_bitmap + 20,
                       static_cast<std::uint32_t>(first.width * first.height * bytes));
  PutAt<std::uint16_t>(b, off_setup + 140, 0x5453);
  PutAt<std::uint16_t>(b, off_setup + 142, static_cast<std::uint16_t>(kSetup));
  PutAt<std::uint32_t>(b, off_setup + 768, static_cast<std::uint32_t>(frame_rate));
  PutAt<std::uint32_t>(b, off_setup + 896, static_cast<std::uint32_t>(real_bits));
  PutAt<std::uint32_t>(b, tagged, static_cast<std::uint32_t>(time_block));
  PutAt<std::uint16_t>(b, tagged + 4, kTimeOnly);
  for (std::uint32_t i = 0; i < count; ++i) {
    const double t = 1000.0 + i / frame_rate;  // a trigger's clock: seconds and 1/2^32 fractions
    PutAt<std::uint32_t>(b, tagged + 8 + 8 * i,
                         static_cast<std::uint32_t>((t - std::floor(t)) * 4294967296.0));
    PutAt<std::uint32_t>(b, tagged + 8 + 8 * i + 4, static_cast<std::uint32_t>(std::floor(t)));
  }
  std::size_t at = off_images + 8ull * count;
  const std::size_t image_bytes = static_cast<std::size_t>(first.width) *
                                  static_cast<std::size_t>(first.height) *
                                  static_cast<std::size_t>(bytes);
  for (std::uint32_t i = 0; i < count; ++i) {
    PutAt<std::int64_t>(b, off_images + 8 * i, static_cast<std::int64_t>(at));
    PutAt<std::uint32_t>(b, at, 12);  // AnnotationSize: itself, 4 bytes of annotation, ImageSize
    PutAt<std::uint32_t>(b, at + 8, static_cast<std::uint32_t>(image_bytes));
    const Image& f = frames[i];
    for (int y = 0; y < f.height; ++y) {
      for (int x = 0; x < f.width; ++x) {
        const std::size_t p = at + 12 +
                              static_cast<std::size_t>((f.height - 1 - y) * f.width + x) *
                                  static_cast<std::size_t>(bytes);
        const auto v = static_cast<std::uint16_t>(StoredLevel(f.at(x, y), 8 * bytes));
        if (bytes == 2) {
          PutAt<std::uint16_t>(b, p, v);
        } else {
          PutAt<std::uint8_t>(b, p, static_cast<std::uint8_t>(v));
        }
      }
    }
    at += 12 + image_bytes;
  }
  std::ofstream out(path, std::ios::binary);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  if (!out)
    throw core::InputError(core::Error{core::Location{path.string(), 0, 0, {}},
                                       "cannot write the cine file", "a writable folder"});
}

}  // namespace rocklab::dic
