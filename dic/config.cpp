#include "dic/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "dic/image.hpp"

namespace rocklab::dic {

void ImagesOptions::Describe(core::Schema<ImagesOptions>& s) {
  s.Field("folder", &ImagesOptions::folder, "folder of the frames, relative to the config");
  s.Field("file", &ImagesOptions::file,
          "or one file: a multi-page TIFF or a video, relative to the config");
  s.Field("pattern", &ImagesOptions::pattern, "file name pattern (* and ?), natural sort order")
      .NonEmpty();
  s.Field("pixel_size", &ImagesOptions::pixel_size,
          "object size of a pixel (from a scale or target): fields.h5 gains /u_mm, /v_mm")
      .Unit("m/px")
      .Above(0);
  s.Field("frame_rate", &ImagesOptions::frame_rate,
          "camera frame rate; a cine, OME-TIFF or ImageJ stack with frame times of its own needs "
          "none (a rate given must agree)")
      .Unit("1/s")
      .Above(0);
  s.Field("time_of_first_frame", &ImagesOptions::time_of_first_frame,
          "time of frame 0 on the gauge clock")
      .Unit("s");
}

void ImagesOptions::Validate(core::TableChecker& check) const {
  if (folder.empty() == file.empty()) {
    check.Fail(folder.empty() ? "folder" : "file",
               folder.empty() ? "missing key 'images.folder' (or 'images.file')"
                              : "both 'images.folder' and 'images.file' given",
               "either folder (with pattern) or file");
  }
}

void RoiOptions::LoadMask() {
  if (shape != RoiShape::kMask) return;
  const Image m = LoadImage(mask);
  mask_width_ = m.width;
  mask_height_ = m.height;
  mask_pixels_.resize(m.pixels.size());
  std::size_t inside = 0;
  for (std::size_t i = 0; i < m.pixels.size(); ++i) inside += mask_pixels_[i] = m.pixels[i] > 0;
  if (inside == 0) {
    throw core::InputError(core::Error{
        core::Location{mask.string(), 0, 0, "roi.mask"}, "the mask has no nonzero pixel",
        "an image whose nonzero pixels mark the region of interest"});
  }
}

bool RoiOptions::Contains(double x, double y) const {
  switch (shape) {
    case RoiShape::kMask: {
      ROCKLAB_CHECK(!mask_pixels_.empty(), "RoiOptions::LoadMask was not called");
      const auto i = static_cast<long>(std::lround(x)), j = static_cast<long>(std::lround(y));
      if (i < 0 || j < 0 || i >= mask_width_ || j >= mask_height_) return false;
      return mask_pixels_[static_cast<std::size_t>(j) * static_cast<std::size_t>(mask_width_) +
                          static_cast<std::size_t>(i)] != 0;
    }
    case RoiShape::kCircle:
      return (x - center[0]) * (x - center[0]) + (y - center[1]) * (y - center[1]) <=
             radius * radius;
    case RoiShape::kRectangle:
      return x >= corner[0] && y >= corner[1] && x <= corner[0] + size[0] &&
             y <= corner[1] + size[1];
    case RoiShape::kPolygon: {
      bool inside = false;  // even-odd rule
      for (std::size_t i = 0, j = points.size() - 1; i < points.size(); j = i++) {
        const auto& a = points[i];
        const auto& b = points[j];
        if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0])
          inside = !inside;
      }
      return inside;
    }
  }
  return false;
}

std::array<double, 4> RoiOptions::BoundingBox() const {
  if (shape == RoiShape::kCircle) {
    return {center[0] - radius, center[1] - radius, center[0] + radius, center[1] + radius};
  }
  if (shape == RoiShape::kRectangle)
    return {corner[0], corner[1], corner[0] + size[0], corner[1] + size[1]};
  if (shape == RoiShape::kMask) {
    ROCKLAB_CHECK(!mask_pixels_.empty(), "RoiOptions::LoadMask was not called");
    std::array<double, 4> b = {1e300, 1e300, -1e300, -1e300};
    for (int j = 0; j < mask_height_; ++j) {
      for (int i = 0; i < mask_width_; ++i) {
        if (!mask_pixels_[static_cast<std::size_t>(j) * static_cast<std::size_t>(mask_width_) +
                          static_cast<std::size_t>(i)])
          continue;
        b = {std::min(b[0], 1.0 * i), std::min(b[1], 1.0 * j), std::max(b[2], 1.0 * i),
             std::max(b[3], 1.0 * j)};
      }
    }
    return b;
  }
  std::array<double, 4> b = {points[0][0], points[0][1], points[0][0], points[0][1]};
  for (const auto& p : points) {
    b[0] = std::min(b[0], p[0]);
    b[1] = std::min(b[1], p[1]);
    b[2] = std::max(b[2], p[0]);
    b[3] = std::max(b[3], p[1]);
  }
  return b;
}

void RoiOptions::Describe(core::Schema<RoiOptions>& s) {
  s.Field("shape", &RoiOptions::shape, "region of interest");
  s.Field("center", &RoiOptions::center, "circle centre").Unit("px");
  s.Field("radius", &RoiOptions::radius, "circle radius").Unit("px").Min(0);
  s.Field("corner", &RoiOptions::corner, "rectangle top-left corner").Unit("px");
  s.Field("size", &RoiOptions::size, "rectangle width and height").Unit("px").Min(0);
  s.Field("points", &RoiOptions::points, "polygon vertices").Unit("px");
  s.Field("mask", &RoiOptions::mask, "mask image (nonzero: inside), relative to the config");
}

void RoiOptions::Validate(core::TableChecker& check) const {
  if (shape == RoiShape::kCircle && !(radius > 0))
    check.Fail("radius", "missing key 'roi.radius'", "a circle needs radius > 0 (px)");
  if (shape == RoiShape::kRectangle && !(size[0] > 0 && size[1] > 0)) {
    check.Fail("size", fmt::format("roi.size = [{}, {}]", size[0], size[1]),
               "a rectangle needs size = [width, height] > 0 (px)");
  }
  if (shape == RoiShape::kPolygon && points.size() < 3)
    check.Fail("points", "roi.points has fewer than 3 vertices", "a polygon");
  if (shape == RoiShape::kMask && mask.empty())
    check.Fail("mask", "missing key 'roi.mask'", "a mask image file for shape \"mask\"");
}

void CorrelationOptions::Describe(core::Schema<CorrelationOptions>& s) {
  s.Field("subset_radius", &CorrelationOptions::subset_radius,
          "subset half width; subsets of (2r+1)^2 px")
      .Unit("px")
      .Min(3)
      .Max(100);
  s.Field("step", &CorrelationOptions::step, "distance between points").Unit("px").Min(1);
  s.Field("shape_function", &CorrelationOptions::shape_function,
          "subset shape function: affine (6 parameters) or quadratic (12; finer resolution, "
          "twice the noise)");
  s.Field("interpolation", &CorrelationOptions::interpolation, "sub-pixel interpolation");
  s.Field("prefilter_sigma", &CorrelationOptions::prefilter_sigma,
          "Gaussian prefilter of the frames; 0: none")
      .Unit("px")
      .Min(0);
  s.Field("reference", &CorrelationOptions::reference,
          "reference: frame 0; the previous frame; or auto, moved to the current frame when the "
          "median ZNCC falls below "
          "update_zncc (displacements always accumulated back to frame 0)");
  s.Field("update_zncc", &CorrelationOptions::update_zncc,
          "auto reference: median ZNCC that moves the reference")
      .Above(0)
      .Below(1);
  s.Field("tolerance", &CorrelationOptions::tolerance,
          "IC-GN stops when its update (gradient terms times the subset radius) is below")
      .Unit("px")
      .Above(0);
  s.Field("min_zncc", &CorrelationOptions::min_zncc, "points below this ZNCC are invalid")
      .Min(0)
      .Max(1);
  s.Field("search_radius", &CorrelationOptions::search_radius,
          "integer search half width around a seed")
      .Unit("px")
      .Min(1);
  s.Field("threads", &CorrelationOptions::threads,
          "matching threads (results do not depend on it); 0: one per core")
      .Min(0);
}

void StrainOptions::Describe(core::Schema<StrainOptions>& s) {
  s.Field("window", &StrainOptions::window, "points per side of the local least-squares fit")
      .Min(1);
  s.Field("measure", &StrainOptions::measure,
          "the strain the fields hold: green_lagrange (E = (F^T F - I) / 2), engineering (small "
          "strain, the displacement gradient's symmetric part) or logarithmic (Hencky, ln of the "
          "stretch)");
}

void CrackDetectOptions::Describe(core::Schema<CrackDetectOptions>& s) {
  s.Field("enabled", &CrackDetectOptions::enabled, "detect the crack onset");
  s.Field("jump", &CrackDetectOptions::jump,
          "jump across a pair of neighbours (the quadratic extrapolations of each side to their "
          "midpoint apart) that can flag it")
      .Unit("px")
      .Above(0);
  s.Field("jump_sigmas", &CrackDetectOptions::jump_sigmas,
          "a jump flags only this many robust standard deviations above the jumps around it (a "
          "smooth field's are alike)")
      .Above(0);
  s.Field("decorrelation", &CrackDetectOptions::decorrelation,
          "1 - ZNCC above this multiple of the frame's median flags a point")
      .Above(1);
  s.Field("min_decorrelation", &CrackDetectOptions::min_decorrelation, "and 1 - ZNCC above this")
      .Above(0)
      .Below(1);
  s.Field("min_length", &CrackDetectOptions::min_length,
          "extent of a connected cluster of flagged points that makes a crack")
      .Unit("px")
      .Above(0);
  s.Field("min_evidence", &CrackDetectOptions::min_evidence,
          "points of evidence (a jump, a torn pattern) such a cluster must hold: failed points "
          "alone are not a crack")
      .Min(1);
}

void OutputOptions::Describe(core::Schema<OutputOptions>& s) {
  s.Field("field", &OutputOptions::field, "field of the PNG overlays");
  s.Field("frames", &OutputOptions::frames,
          "frames to overlay; empty: the last, and the frames before and at the crack onset");
}

void GaugeOptions::Describe(core::Schema<GaugeOptions>& s) {
  s.Field("name", &GaugeOptions::name, "gauge name (the gauges.csv column)").Required().NonEmpty();
  s.Field("kind", &GaugeOptions::kind, "virtual extensometer (line) or area average (area)");
  s.Field("points", &GaugeOptions::points, "line ends, or area corner and opposite corner")
      .Unit("px")
      .Required();
}

void GaugeOptions::Validate(core::TableChecker& check) const {
  if (points.size() != 2)
    check.Fail("points", fmt::format("{} has {} points", check.Dotted("points"), points.size()),
               "2 points");
}

void DicConfig::CheckFrames(int width, int height, std::size_t count) const {
  core::ErrorList errors;
  const auto fail = [&errors](std::string key, std::string what, std::string expected) {
    errors.Add(core::Location{{}, 0, 0, std::move(key)}, std::move(what), std::move(expected));
  };
  if (roi.shape == RoiShape::kMask && (roi.mask_width() != width || roi.mask_height() != height)) {
    fail("roi.mask",
         fmt::format("the mask {} is {} x {} px, the frames {} x {} px", roi.mask.string(),
                     roi.mask_width(), roi.mask_height(), width, height),
         "a mask of the frames' size");
  }
  const auto [x0, y0, x1, y1] = roi.BoundingBox();
  if (!(x1 >= 0 && y1 >= 0 && x0 <= width - 1 && y0 <= height - 1)) {
    fail("roi",
         fmt::format("the ROI [{:.1f}, {:.1f}] to [{:.1f}, {:.1f}] px misses the {} x {} px frames",
                     x0, y0, x1, y1, width, height),
         "an ROI on the frames");
  }
  for (std::size_t g = 0; g < gauge.size(); ++g) {
    for (const auto& [x, y] : gauge[g].points) {
      if (x >= 0 && y >= 0 && x <= width - 1 && y <= height - 1) continue;
      fail(fmt::format("gauge[{}].points", g),
           fmt::format("gauge '{}' has the point [{:.1f}, {:.1f}] px outside the {} x {} px frames",
                       gauge[g].name, x, y, width, height),
           fmt::format("points within [0, {}] x [0, {}] px", width - 1, height - 1));
    }
  }
  for (const int f : output.frames) {
    if (count > 0 && (f < 0 || static_cast<std::size_t>(f) >= count)) {
      fail("output.frames", fmt::format("frame {} is not in the {}-frame sequence", f, count),
           fmt::format("frames from 0 to {}", count - 1));
    }
  }
  errors.ThrowIfAny();
}

void DicConfig::Describe(core::Schema<DicConfig>& s) {
  s.Table("images", &DicConfig::images, "the frame sequence", true);
  s.Table("roi", &DicConfig::roi, "region of interest (reference frame)", true);
  s.Table("correlation", &DicConfig::correlation, "subset correlation");
  s.Table("strain", &DicConfig::strain, "strain computation");
  s.Table("crack", &DicConfig::crack, "crack-onset detection");
  s.Table("output", &DicConfig::output, "PNG overlays");
  s.TableArray("gauge", &DicConfig::gauge, "virtual strain gauges");
}

}  // namespace rocklab::dic
