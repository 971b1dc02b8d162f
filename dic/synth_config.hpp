// The `rocklab synth speckle` configuration: a camera, a speckle pattern and a displacement field
// that grows linearly from zero at frame 0 to its full size at the last frame.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/config.hpp"
#include "dic/speckle.hpp"

namespace rocklab::dic {

struct CameraOptions {
  int width = 256;            // px
  int height = 256;           // px
  int bit_depth = 8;          // bits per sample of the written PNG (8 or 16)
  double full_scale = 255.0;  // grey level of intensity 1 (4095 for a 12-bit camera in 16-bit words)
  double noise = 0.0;         // grey levels, standard deviation
  double frame_rate = 1e5;    // frames per second
  double dot_sigma = 1.6;     // px
  double density = 0.45;      // dots per (3 sigma)^2
  int supersample = 4;
  static void Describe(core::Schema<CameraOptions>& s);
};

struct FieldOptions {
  std::string kind = "translation";  // translation, rotation, strain, sinusoid
  std::array<double, 2> translation{};  // px at the last frame
  double angle = 0.0;                // rad at the last frame
  std::array<double, 3> strain{};    // exx, eyy, exy at the last frame
  double amplitude = 0.0;            // px, sinusoid along x
  double wavelength = 64.0;          // px
  std::array<double, 2> center{};    // px; rotation and strain centre (default: image centre)
  // The field at fraction s (0..1) of its full size.
  DisplacementField At(double s, double cx, double cy) const;
  static void Describe(core::Schema<FieldOptions>& s);
};

struct SpeckleSynthConfig {
  std::uint64_t seed = 1;
  int frames = 5;
  CameraOptions camera;
  FieldOptions field;
  static void Describe(core::Schema<SpeckleSynthConfig>& s);
};

}  // namespace rocklab::dic
