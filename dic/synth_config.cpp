#include "dic/synth_config.hpp"

#include <fmt/format.h>

#include "core/machine.hpp"

namespace rocklab::dic {

void CameraOptions::Describe(core::Schema<CameraOptions>& s) {
  s.Field("width", &CameraOptions::width, "frame width").Unit("px").Min(32).Max(16384);
  s.Field("height", &CameraOptions::height, "frame height").Unit("px").Min(32).Max(16384);
  s.Field("bit_depth", &CameraOptions::bit_depth, "bits per sample of the PNG files (8 or 16)")
      .Min(8)
      .Max(16)
      .Check([](const int& b) { return b == 8 || b == 16; }, "must be 8 or 16");
  s.Field("full_scale", &CameraOptions::full_scale, "grey level of full intensity").Above(0);
  s.Field("noise", &CameraOptions::noise, "Gaussian noise, standard deviation in grey levels")
      .Min(0);
  s.Field("frame_rate", &CameraOptions::frame_rate, "frames per second").Unit("1/s").Above(0);
  s.Field("dot_sigma", &CameraOptions::dot_sigma, "speckle dot size (Gaussian sigma)")
      .Unit("px")
      .Above(0.3);
  s.Field("density", &CameraOptions::density, "dots per (3 sigma)^2").Above(0);
  s.Field("supersample", &CameraOptions::supersample, "sub-samples per pixel side").Min(1).Max(16);
}

DisplacementField FieldOptions::At(double s, double cx, double cy) const {
  switch (kind) {
    case FieldKind::kRotation:
      return Rotation(s * angle, cx, cy);
    case FieldKind::kStrain:
      return HomogeneousStrain(s * strain[0], s * strain[1], s * strain[2], cx, cy);
    case FieldKind::kSinusoid:
      return Sinusoid(s * amplitude, wavelength);
    case FieldKind::kBrazilian:
      return BrazilianDisc(cx, cy, radius, s * tensile_strain, poisson);
    case FieldKind::kTranslation:
      break;
  }
  return Translation(s * translation[0], s * translation[1]);
}

void FieldOptions::Describe(core::Schema<FieldOptions>& s) {
  s.Field("kind", &FieldOptions::kind, "displacement field");
  s.Field("translation", &FieldOptions::translation, "rigid translation at the last frame")
      .Unit("px");
  s.Field("angle", &FieldOptions::angle, "rotation at the last frame").Unit("rad");
  s.Field("strain", &FieldOptions::strain, "exx, eyy, exy at the last frame");
  s.Field("amplitude", &FieldOptions::amplitude, "sinusoid amplitude at the last frame").Unit("px");
  s.Field("wavelength", &FieldOptions::wavelength, "sinusoid wavelength").Unit("px").Above(0);
  s.Field("radius", &FieldOptions::radius, "brazilian: disc radius").Unit("px").Above(0);
  s.Field("tensile_strain", &FieldOptions::tensile_strain,
          "brazilian: centre tensile stress over E at the last frame");
  s.Field("poisson", &FieldOptions::poisson, "brazilian: Poisson's ratio").Min(0).Below(0.5);
  s.Field("center", &FieldOptions::center,
          "centre of rotation, strain and the disc; [0, 0]: the image centre")
      .Unit("px");
}

double CrackOptions::OpeningAt(int f, int frames) const {
  if (!enabled || f < onset_frame) return 0.0;
  if (frames - 1 <= onset_frame) return opening;
  return opening_at_onset +
         (opening - opening_at_onset) * (f - onset_frame) / (frames - 1 - onset_frame);
}

void CrackOptions::Describe(core::Schema<CrackOptions>& s) {
  s.Field("enabled", &CrackOptions::enabled,
          "open a crack along the vertical line through the field centre");
  s.Field("onset_frame", &CrackOptions::onset_frame, "first frame with the crack open").Min(1);
  s.Field("opening_at_onset", &CrackOptions::opening_at_onset, "opening at the onset frame")
      .Unit("px")
      .Above(0);
  s.Field("opening", &CrackOptions::opening, "opening at the last frame").Unit("px").Above(0);
  s.Field("length", &CrackOptions::length,
          "crack length, centred on the field centre; 0: the frame height")
      .Unit("px")
      .Min(0);
  s.Field("intensity", &CrackOptions::intensity,
          "intensity seen in the gap (0 black, 1 full scale)")
      .Min(0)
      .Max(1);
}

std::array<double, 2> SpeckleSynthConfig::Centre() const {
  if (field.center[0] != 0.0 || field.center[1] != 0.0) return field.center;
  return {0.5 * (camera.width - 1), 0.5 * (camera.height - 1)};
}

void SpeckleSynthConfig::Validate(core::TableChecker& check) const {
  // The true fields of every frame are kept for truth.h5: 8 bytes a pixel a frame.
  const double bytes = 8.0 * frames * static_cast<double>(camera.width) * camera.height;
  if (bytes > 0.5 * core::PhysicalMemoryBytes()) {
    check.Fail(
        "frames",
        fmt::format(
            "{} frames of {} x {} px: their true fields need {}, more than this machine can give",
            frames, camera.width, camera.height, core::ByteText(bytes)),
        "fewer or smaller frames");
  }
  if (crack.enabled && crack.onset_frame >= frames) {
    check.Fail("crack",
               fmt::format("crack.onset_frame = {} is not a frame of the {}-frame sequence",
                           crack.onset_frame, frames),
               "onset_frame < frames");
  }
}

void SpeckleSynthConfig::Describe(core::Schema<SpeckleSynthConfig>& s) {
  s.Field("seed", &SpeckleSynthConfig::seed, "random seed (pattern and noise)");
  s.Field("frames", &SpeckleSynthConfig::frames, "frames including the reference")
      .Min(2)
      .Max(10000);
  s.Table("camera", &SpeckleSynthConfig::camera, "camera and pattern");
  s.Table("field", &SpeckleSynthConfig::field, "displacement field");
  s.Table("crack", &SpeckleSynthConfig::crack, "a crack opening across the loaded diameter");
}

}  // namespace rocklab::dic
