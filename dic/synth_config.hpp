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
  int width = 256;    // px
  int height = 256;   // px
  int bit_depth = 8;  // bits per sample of the written PNG (8 or 16)
  double full_scale =
      255.0;                // grey level of intensity 1 (4095 for a 12-bit camera in 16-bit words)
  double noise = 0.0;       // grey levels, standard deviation
  double frame_rate = 1e5;  // frames per second
  double dot_sigma = 1.6;   // px
  double density = 0.45;    // dots per (3 sigma)^2
  int supersample = 4;
  static void Describe(core::Schema<CameraOptions>& s);
};

// The displacement field a synthetic sequence applies.
enum class FieldKind { kTranslation, kRotation, kStrain, kSinusoid, kBrazilian };

struct FieldOptions {
  FieldKind kind = FieldKind::kTranslation;
  std::array<double, 2> translation{};  // px at the last frame
  double angle = 0.0;                   // rad at the last frame
  std::array<double, 3> strain{};       // exx, eyy, exy at the last frame
  double amplitude = 0.0;               // px, sinusoid along x
  double wavelength = 64.0;             // px
  double radius = 100.0;                // px, brazilian: disc radius
  double tensile_strain = 0.0;          // -, brazilian: sigma_t / E at the centre at the last frame
  double poisson = 0.25;                // -, brazilian
  std::array<double, 2> center{};  // px; rotation, strain and disc centre (default: image centre)
  // The field at fraction s (0..1) of its full size.
  DisplacementField At(double s, double cx, double cy) const;
  static void Describe(core::Schema<FieldOptions>& s);
};

// A crack along the vertical line through the field's centre (the disc's loaded diameter),
// opening from `onset_frame` on: opening_at_onset px there, growing linearly to `opening` px
// at the last frame.
struct CrackOptions {
  bool enabled = false;
  int onset_frame = 1;
  double opening_at_onset = 0.5;  // px
  double opening = 2.0;           // px at the last frame
  double length = 0.0;            // px, centred on the field centre; 0: the whole frame height
  double intensity = 0.1;         // 0..1, what the camera sees in the gap
  // The opening at frame f of a sequence of `frames` frames (0 before the onset).
  double OpeningAt(int f, int frames) const;
  static void Describe(core::Schema<CrackOptions>& s);
};

struct SpeckleSynthConfig {
  std::uint64_t seed = 1;
  int frames = 5;
  CameraOptions camera;
  FieldOptions field;
  CrackOptions crack;
  // The centre of rotation, strain, disc and crack: field.center, or the image centre.
  std::array<double, 2> Centre() const;
  static void Describe(core::Schema<SpeckleSynthConfig>& s);
  void Validate(core::TableChecker& check) const;
};

}  // namespace rocklab::dic

template <>
struct rocklab::core::EnumNames<rocklab::dic::FieldKind> {
  static constexpr std::array<std::pair<rocklab::dic::FieldKind, std::string_view>, 5> kValues{
      {{rocklab::dic::FieldKind::kTranslation, "translation"},
       {rocklab::dic::FieldKind::kRotation, "rotation"},
       {rocklab::dic::FieldKind::kStrain, "strain"},
       {rocklab::dic::FieldKind::kSinusoid, "sinusoid"},
       {rocklab::dic::FieldKind::kBrazilian, "brazilian"}}};
};
