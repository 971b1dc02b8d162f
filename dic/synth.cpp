#include "dic/synth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "dic/image.hpp"
#include "dic/speckle.hpp"

namespace rocklab::dic {

std::string TrackingToml(const DicConfig& config) {
  return core::ConfigToToml(config, "Track the frames written by `rocklab synth speckle`.",
                            {"roi.shape", "correlation.subset_radius", "correlation.step"});
}

DicConfig TrackingConfig(const SpeckleSynthConfig& c) {
  DicConfig t;
  t.images.folder = "frames";
  t.images.pattern = "frame_*.png";
  t.images.frame_rate = c.camera.frame_rate;
  const auto [cx, cy] = c.Centre();
  t.roi.shape = RoiShape::kCircle;
  t.roi.center = {cx, cy};
  t.roi.radius = c.field.kind == FieldKind::kBrazilian
                     ? 0.85 * c.field.radius
                     : 0.4 * std::min(c.camera.width, c.camera.height);
  return t;
}

std::array<double, 2> RenderSpeckle(const SpeckleSynthConfig& c, const std::vector<double>& scale,
                                    const std::vector<double>& opening,
                                    const core::OutputFolder& out, bool truth_fields) {
  SpeckleOptions o;
  o.width = c.camera.width;
  o.height = c.camera.height;
  o.bit_depth = c.camera.bit_depth;
  o.full_scale = c.camera.full_scale;
  o.noise = c.camera.noise;
  o.dot_sigma = c.camera.dot_sigma;
  o.density = c.camera.density;
  o.supersample = c.camera.supersample;
  o.seed = c.seed;
  const SpecklePattern pattern(o);
  std::filesystem::create_directories(out.File("frames"));
  const auto [cx, cy] = c.Centre();
  const auto frames = static_cast<std::size_t>(c.frames);
  ROCKLAB_CHECK(scale.size() == frames && opening.size() == frames,
                "one scale and one opening per frame");
  const std::size_t w = static_cast<std::size_t>(o.width), h = static_cast<std::size_t>(o.height);
  std::vector<float> tu(truth_fields ? frames * w * h : 0), tv(tu.size());
  CrackOpening crack;
  crack.x = cx;
  const double half = c.crack.length > 0 ? 0.5 * c.crack.length : static_cast<double>(o.height);
  crack.y0 = cy - half;
  crack.y1 = cy + half;
  crack.intensity = c.crack.intensity;
  for (std::size_t f = 0; f < frames; ++f) {
    const auto field = c.field.At(scale[f], cx, cy);
    crack.opening = opening[f];
    SaveImage(pattern.Render(field, f, &crack),
              out.File(fmt::format("frames/frame_{:04d}.png", f)));
    for (std::size_t y = 0; truth_fields && y < h; ++y) {
      for (std::size_t x = 0; x < w; ++x) {
        const auto d = field(static_cast<double>(x), static_cast<double>(y));
        const std::size_t i = (f * h + y) * w + x;
        tu[i] =
            static_cast<float>(d[0] + crack.Jump(static_cast<double>(x), static_cast<double>(y)));
        tv[i] = static_cast<float>(d[1]);
      }
    }
  }
  if (truth_fields) {
    core::H5Writer h5(out.File("truth.h5"));
    h5.Write<double>("/scale", scale, {frames}, "", "fraction of the field's full size per frame");
    h5.Write<float>("/u", tu, {frames, h, w}, "px",
                    "true horizontal displacement of the material point at each reference pixel");
    h5.Write<float>("/v", tv, {frames, h, w}, "px", "true vertical displacement");
    h5.Write<double>("/crack_opening", opening, {frames}, "px",
                     "crack opening per frame (0: closed or no crack)");
    h5.Commit();
  }
  return {crack.y0, crack.y1};
}

void WriteSpeckleSequence(const SpeckleSynthConfig& c, const core::OutputFolder& out) {
  std::vector<double> scale(static_cast<std::size_t>(c.frames)), opening(scale.size());
  for (std::size_t f = 0; f < scale.size(); ++f) {
    scale[f] = static_cast<double>(f) / static_cast<double>(c.frames - 1);
    opening[f] = c.crack.OpeningAt(static_cast<int>(f), c.frames);
  }
  const auto [cx, cy] = c.Centre();
  const auto [y0, y1] = RenderSpeckle(c, scale, opening, out);
  core::WriteFileAtomic(out.File("dic.toml"), TrackingToml(TrackingConfig(c)));
  nlohmann::json truth = {{"frames", c.frames}};
  if (c.crack.enabled) {
    truth["crack_onset_frame"] = c.crack.onset_frame;
    truth["crack_onset_time_s"] = c.crack.onset_frame / c.camera.frame_rate;
    truth["crack_line"] = {{"x", cx}, {"y0", y0}, {"y1", y1}};
  }
  core::WriteSummary(out, "synth speckle", truth, core::ConfigToJson(c));
}

}  // namespace rocklab::dic
