#include "core/png.hpp"

#include <fmt/format.h>
#include <png.h>
#include <zlib.h>

#include <bit>
#include <csetjmp>
#include <cstdio>

#include "core/error.hpp"

namespace rocklab::core {

namespace {

// Where libpng writes: the file's bytes, or the message of the error that stopped it.
struct Sink {
  std::string bytes;
  char error[256] = {};
};

void Append(png_structp png, png_bytep data, png_size_t n) {
  static_cast<Sink*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), n);
}

void Flush(png_structp) {}

[[noreturn]] void Fail(png_structp png, png_const_charp message) {
  Sink* sink = static_cast<Sink*>(png_get_error_ptr(png));
  std::snprintf(sink->error, sizeof sink->error, "%s", message);
  png_longjmp(png, 1);
}

void Ignore(png_structp, png_const_charp) {}

int ColourType(int channels) {
  switch (channels) {
    case 1:
      return PNG_COLOR_TYPE_GRAY;
    case 3:
      return PNG_COLOR_TYPE_RGB;
    default:
      return PNG_COLOR_TYPE_RGB_ALPHA;
  }
}

// libpng's error path is a longjmp back into this frame, so it holds no C++ object with a
// destructor; false (sink.error set) on an error.
bool Encode(const PngPicture& p, PngCompression compression, Sink& sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, Fail, Ignore);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &sink, Append, Flush);
  if (compression == PngCompression::kFast) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, 1);
    png_set_compression_strategy(png, Z_RLE);
  } else {
    png_set_compression_level(png, 9);
  }
  png_set_IHDR(png, info, static_cast<png_uint_32>(p.width), static_cast<png_uint_32>(p.height),
               p.bit_depth, ColourType(p.channels), PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (p.channels >= 3) png_set_bgr(png);
  // PNG stores 16-bit samples big-endian.
  if (p.bit_depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  for (int y = 0; y < p.height; ++y)
    png_write_row(png, p.data + static_cast<std::size_t>(y) * p.stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string EncodePng(const PngPicture& p, PngCompression compression) {
  const bool shape_ok =
      p.data != nullptr && p.width > 0 && p.height > 0 &&
      (p.channels == 1 || p.channels == 3 || p.channels == 4) &&
      (p.bit_depth == 8 || p.bit_depth == 16) &&
      p.stride >= static_cast<std::size_t>(p.width * p.channels * p.bit_depth / 8);
  if (!shape_ok) {
    throw RuntimeFailure(fmt::format(
        "cannot encode a {}x{} picture of {} channel(s), {} bit, as PNG (1, 3 or 4 channels of 8 "
        "or 16 bit)",
        p.width, p.height, p.channels, p.bit_depth));
  }
  Sink sink;
  if (!Encode(p, compression, sink))
    throw RuntimeFailure(fmt::format("PNG encoding failed: {}", sink.error));
  return std::move(sink.bytes);
}

BgrImage ReadPngBgr(const std::filesystem::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  const std::string name = file.string();
  BgrImage out;
  if (png_image_begin_read_from_file(&image, name.c_str()) != 0) {
    image.format = PNG_FORMAT_BGR;
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    out.pixels.resize(PNG_IMAGE_SIZE(image));
    const png_color white{255, 255, 255};
    if (png_image_finish_read(&image, &white, out.pixels.data(), 0, nullptr) != 0) return out;
  }
  const std::string reason = image.message;
  png_image_free(&image);
  throw RuntimeFailure(fmt::format("cannot read the PNG {}: {}", name, reason));
}

}  // namespace rocklab::core
