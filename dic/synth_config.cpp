#include "dic/synth_config.hpp"

namespace rocklab::dic {

void CameraOptions::Describe(core::Schema<CameraOptions>& s) {
  s.Field("width", &CameraOptions::width, "frame width").Unit("px").Min(32);
  s.Field("height", &CameraOptions::height, "frame height").Unit("px").Min(32);
  s.Field("bit_depth", &CameraOptions::bit_depth, "bits per sample of the PNG files (8 or 16)").Min(8).Max(16)
      .Check([](const int& b) { return b == 8 || b == 16; }, "must be 8 or 16");
  s.Field("full_scale", &CameraOptions::full_scale, "grey level of full intensity").Above(0);
  s.Field("noise", &CameraOptions::noise, "Gaussian noise, standard deviation in grey levels").Min(0);
  s.Field("frame_rate", &CameraOptions::frame_rate, "frames per second").Unit("1/s").Above(0);
  s.Field("dot_sigma", &CameraOptions::dot_sigma, "speckle dot size (Gaussian sigma)").Unit("px").Above(0.3);
  s.Field("density", &CameraOptions::density, "dots per (3 sigma)^2").Above(0);
  s.Field("supersample", &CameraOptions::supersample, "sub-samples per pixel side").Min(1).Max(16);
}

DisplacementField FieldOptions::At(double s, double cx, double cy) const {
  if (center[0] != 0.0 || center[1] != 0.0) {
    cx = center[0];
    cy = center[1];
  }
  if (kind == "rotation") return Rotation(s * angle, cx, cy);
  if (kind == "strain") return HomogeneousStrain(s * strain[0], s * strain[1], s * strain[2], cx, cy);
  if (kind == "sinusoid") return Sinusoid(s * amplitude, wavelength);
  return Translation(s * translation[0], s * translation[1]);
}

void FieldOptions::Describe(core::Schema<FieldOptions>& s) {
  s.Field("kind", &FieldOptions::kind, "displacement field").OneOf({"translation", "rotation", "strain", "sinusoid"});
  s.Field("translation", &FieldOptions::translation, "rigid translation at the last frame").Unit("px");
  s.Field("angle", &FieldOptions::angle, "rotation at the last frame").Unit("rad");
  s.Field("strain", &FieldOptions::strain, "exx, eyy, exy at the last frame");
  s.Field("amplitude", &FieldOptions::amplitude, "sinusoid amplitude at the last frame").Unit("px");
  s.Field("wavelength", &FieldOptions::wavelength, "sinusoid wavelength").Unit("px").Above(0);
  s.Field("center", &FieldOptions::center, "centre of rotation and strain; [0, 0]: the image centre").Unit("px");
}

void SpeckleSynthConfig::Describe(core::Schema<SpeckleSynthConfig>& s) {
  s.Field("seed", &SpeckleSynthConfig::seed, "random seed (pattern and noise)");
  s.Field("frames", &SpeckleSynthConfig::frames, "frames including the reference").Min(2).Max(10000);
  s.Table("camera", &SpeckleSynthConfig::camera, "camera and pattern");
  s.Table("field", &SpeckleSynthConfig::field, "displacement field");
}

}  // namespace rocklab::dic
