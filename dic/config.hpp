// The `rocklab dic track` configuration (keys as in docs/dic.md, generated from these schemas).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "dic/strain.hpp"

namespace rocklab::dic {

enum class RoiShape { kCircle, kRectangle, kPolygon, kMask };
enum class ReferencePolicy { kFixed, kIncremental, kAuto };
enum class Interpolation { kBSpline5, kBSpline3, kBicubic, kBilinear };
enum class ShapeFunction { kAffine, kQuadratic };
enum class OverlayField { kU, kV, kExx, kEyy, kExy, kE1, kE2, kZncc };
enum class GaugeKind { kLine, kArea };

struct ImagesOptions {
  std::filesystem::path folder;      // relative to the config
  std::filesystem::path file;        // or: a multi-page TIFF or a video
  std::string pattern = "*.png";     // natural sort order; frame 0 is the reference
  std::optional<double> frame_rate;  // frames per second; from the file when it has times
  double time_of_first_frame = 0.0;  // s on the gauge clock
  std::optional<double> pixel_size;  // m per px: fields in mm as well
  static void Describe(core::Schema<ImagesOptions>& s);
  void Validate(core::TableChecker& check) const;
};

struct RoiOptions {
  RoiShape shape = RoiShape::kCircle;
  std::array<double, 2> center{};             // px
  double radius = 0.0;                        // px
  std::array<double, 2> corner{};             // px, rectangle top-left
  std::array<double, 2> size{};               // px, rectangle width and height
  std::vector<std::array<double, 2>> points;  // px, polygon vertices
  std::filesystem::path mask;                 // image: nonzero pixels are inside
  // Reads the mask image (shape "mask"); InputError when it is unreadable or empty.
  void LoadMask();
  bool Contains(double x, double y) const;
  // [x0, y0, x1, y1] px of the shape.
  std::array<double, 4> BoundingBox() const;
  int mask_width() const { return mask_width_; }  // px; 0 before LoadMask
  int mask_height() const { return mask_height_; }
  static void Describe(core::Schema<RoiOptions>& s);
  void Validate(core::TableChecker& check) const;

 private:
  std::vector<std::uint8_t> mask_pixels_;
  int mask_width_ = 0, mask_height_ = 0;
};

struct CorrelationOptions {
  int subset_radius = 10;  // px (21 x 21 subsets)
  int step = 5;            // px between points
  ShapeFunction shape_function = ShapeFunction::kAffine;
  Interpolation interpolation =
      Interpolation::kBSpline3;  // on the trade table's Pareto front (docs/dic.md)
  double prefilter_sigma = 0.8;  // px, Gaussian prefilter of the frames; 0: none
  ReferencePolicy reference = ReferencePolicy::kFixed;
  double update_zncc = 0.95;  // -, auto: move the reference when the median ZNCC falls below
  double tolerance = 1e-4;    // px, IC-GN stops when the update is smaller
  double min_zncc = 0.8;      // -, points below are invalid
  int search_radius = 40;     // px, integer search around a seed
  int threads = 0;            // matching threads; 0: one per core (rocklab dic track --threads)
  static void Describe(core::Schema<CorrelationOptions>& s);
};

struct StrainOptions {
  int window = 5;  // points per side of the local least-squares fit
  StrainMeasure measure = StrainMeasure::kGreenLagrange;
  static void Describe(core::Schema<StrainOptions>& s);
};

struct CrackDetectOptions {
  bool enabled = true;
  double jump = 0.1;  // px, a jump across a neighbour pair (crack.hpp) that can flag it
  double jump_sigmas =
      6.0;  // -, ... when it also stands this many robust deviations above its neighbourhood's
  double decorrelation = 20;  // -, 1 - ZNCC above this multiple of the frame's median flags a point
  double min_decorrelation = 1e-2;  // -, ... and above this (ZNCC below 0.99)
  double min_length = 25.0;         // px, extent of a flagged cluster that makes a crack
  int min_evidence = 3;             // -, ... holding at least this many jumps or torn patterns
  static void Describe(core::Schema<CrackDetectOptions>& s);
};

struct OutputOptions {
  OverlayField field = OverlayField::kEyy;
  std::vector<int> frames;  // frames to overlay; empty: the last (and the crack onset's neighbours)
  static void Describe(core::Schema<OutputOptions>& s);
};

struct GaugeOptions {
  std::string name;
  GaugeKind kind = GaugeKind::kLine;          // two points, or a rectangle
  std::vector<std::array<double, 2>> points;  // px: line ends, or area corner and opposite corner
  static void Describe(core::Schema<GaugeOptions>& s);
  void Validate(core::TableChecker& check) const;
};

struct DicConfig {
  ImagesOptions images;
  RoiOptions roi;
  CorrelationOptions correlation;
  StrainOptions strain;
  CrackDetectOptions crack;
  OutputOptions output;
  std::vector<GaugeOptions> gauge;
  static void Describe(core::Schema<DicConfig>& s);
  // InputError (keys without a file: the caller's config) when the mask is not the frames' size,
  // the ROI misses the frames, a gauge point lies outside them, or output.frames names a frame
  // past the `count` of the sequence (0: not checked).
  void CheckFrames(int width, int height, std::size_t count = 0) const;
  // What a track reads besides its config: the frames' folder or file and the mask.
  std::vector<std::filesystem::path> Inputs() const {
    return {images.folder, images.file, roi.mask};
  }
};

}  // namespace rocklab::dic

template <>
struct rocklab::core::EnumNames<rocklab::dic::RoiShape> {
  static constexpr std::array<std::pair<rocklab::dic::RoiShape, std::string_view>, 4> kValues{
      {{rocklab::dic::RoiShape::kCircle, "circle"},
       {rocklab::dic::RoiShape::kRectangle, "rectangle"},
       {rocklab::dic::RoiShape::kPolygon, "polygon"},
       {rocklab::dic::RoiShape::kMask, "mask"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::dic::ReferencePolicy> {
  static constexpr std::array<std::pair<rocklab::dic::ReferencePolicy, std::string_view>, 3>
      kValues{{{rocklab::dic::ReferencePolicy::kFixed, "fixed"},
               {rocklab::dic::ReferencePolicy::kIncremental, "incremental"},
               {rocklab::dic::ReferencePolicy::kAuto, "auto"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::dic::ShapeFunction> {
  static constexpr std::array<std::pair<rocklab::dic::ShapeFunction, std::string_view>, 2> kValues{
      {{rocklab::dic::ShapeFunction::kAffine, "affine"},
       {rocklab::dic::ShapeFunction::kQuadratic, "quadratic"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::dic::OverlayField> {
  static constexpr std::array<std::pair<rocklab::dic::OverlayField, std::string_view>, 8> kValues{
      {{rocklab::dic::OverlayField::kU, "u"},
       {rocklab::dic::OverlayField::kV, "v"},
       {rocklab::dic::OverlayField::kExx, "exx"},
       {rocklab::dic::OverlayField::kEyy, "eyy"},
       {rocklab::dic::OverlayField::kExy, "exy"},
       {rocklab::dic::OverlayField::kE1, "e1"},
       {rocklab::dic::OverlayField::kE2, "e2"},
       {rocklab::dic::OverlayField::kZncc, "zncc"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::dic::GaugeKind> {
  static constexpr std::array<std::pair<rocklab::dic::GaugeKind, std::string_view>, 2> kValues{
      {{rocklab::dic::GaugeKind::kLine, "line"}, {rocklab::dic::GaugeKind::kArea, "area"}}};
};
template <>
struct rocklab::core::EnumNames<rocklab::dic::Interpolation> {
  static constexpr std::array<std::pair<rocklab::dic::Interpolation, std::string_view>, 4> kValues{
      {{rocklab::dic::Interpolation::kBSpline5, "bspline5"},
       {rocklab::dic::Interpolation::kBSpline3, "bspline3"},
       {rocklab::dic::Interpolation::kBicubic, "bicubic"},
       {rocklab::dic::Interpolation::kBilinear, "bilinear"}}};
};
