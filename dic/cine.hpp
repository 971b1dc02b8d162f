// Phantom .cine files (Vision Research's documented layout), the high-speed camera's own format.
//
// CINEFILEHEADER (44 bytes: "CI", the image count, and the offsets of the BITMAPINFOHEADER, the
// SETUP block and the array of 64-bit image offsets), BITMAPINFOHEADER (width, height, 8 or 16
// bits, uncompressed grey: rows bottom-up unless SETUP's bFlipV), SETUP ("TS" at byte 140, its
// length at 142, bFlipV at 760, the frame rate at 768, the sensor's real bits a pixel at 896),
// the tagged blocks after it (type 1002: each image's TIME64 time, 1/2^32 s fractions then
// seconds), and each image behind its annotation (AnnotationSize, ..., ImageSize, pixels).
// Colour, packed 10/12-bit and compressed cines are refused, naming what they are.
#pragma once

#include <filesystem>
#include <vector>

#include "dic/image.hpp"

namespace rocklab::dic {

struct CineMovie {
  std::vector<Image> frames;
  double frame_rate = 0.0;    // 1/s, from SETUP
  int real_bits = 0;          // the sensor's bits a pixel (12 in a 16-bit container)
  std::vector<double> times;  // s from the first frame, from the TimeOnly block; empty without one
};

CineMovie ReadCine(const std::filesystem::path& path);

// A grey 16-bit (or 8-bit) cine of `frames`, bottom-up, with the SETUP fields above and a
// TimeOnly block at 1 / frame_rate: what a camera writes, for tests and virtual sequences.
void WriteCine(const std::filesystem::path& path, const std::vector<Image>& frames,
               double frame_rate, int real_bits);

}  // namespace rocklab::dic
