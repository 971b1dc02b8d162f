// PNG figures: line plots through gnuplot, field overlays through OpenCV.
//
// Line plots (signals, histories, stress-strain curves) are drawn by gnuplot's pngcairo
// terminal: anti-aliased text, tick placement and legends that match what users know from
// publications, with no plotting code of our own to maintain. Series longer than a few pixels
// per point are reduced to the min/max of each pixel column first, which keeps every peak of a
// 1e6-sample record visible. Field overlays (a strain map on a speckle frame) need exact
// pixel placement over an image, so they are drawn with OpenCV. The choice is argued in
// docs/plotting.md. Both write atomically: a figure is complete or absent.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rocklab::core {

enum class SeriesStyle { kLines, kPoints, kLinesPoints };

struct PlotSeries {
  std::string label;      // legend entry; empty keeps it out of the legend
  std::vector<double> x;  // NaN leaves a gap
  std::vector<double> y;
  SeriesStyle style = SeriesStyle::kLines;
  std::string colour;       // "#rrggbb"; empty picks the next of kSeriesColours
  bool right_axis = false;  // plot against the right-hand y axis (y2_label)
};

struct PlotMarker {  // a dashed vertical line, e.g. the crack time
  double x = 0.0;
  std::string label;
};

struct PlotBand {  // a shaded x interval, e.g. a pulse window
  double x0 = 0.0;
  double x1 = 0.0;
  std::string label;
};

struct LinePlot {
  std::string title;
  std::string x_label;  // with unit, e.g. "time (us)"
  std::string y_label;
  std::string y2_label;  // right axis, used when a series has right_axis
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  std::vector<PlotBand> bands;
  bool log_x = false;
  bool log_y = false;
  std::optional<std::pair<double, double>> x_range;
  std::optional<std::pair<double, double>> y_range;
  int width_px = 1000;
  int height_px = 650;
};

// v times k, element by element (a unit change for a plot axis: s to us, Pa to MPa).
std::vector<double> Scaled(const std::vector<double>& v, double k);

// A series of (x, y) points with its legend label, style and axis.
PlotSeries Series(std::string label, std::vector<double> x, std::vector<double> y,
                  SeriesStyle style = SeriesStyle::kLines, bool right_axis = false);

// The default series colours, in order (colour-blind friendly, Wong 2011).
inline const std::vector<std::string> kSeriesColours = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                                        "#e69f00", "#56b4e9", "#000000"};

// Draws `plot` to `png`. RuntimeFailure when gnuplot is missing or fails (its message
// included). The gnuplot executable is $ROCKLAB_GNUPLOT, else `gnuplot` on PATH.
void WriteLinePlot(const LinePlot& plot, const std::filesystem::path& png);

// Min/max reduction of a series to about `buckets` x intervals (each keeps its lowest and
// highest point, in x order). Series shorter than 2 * buckets are returned unchanged.
PlotSeries Decimate(const PlotSeries& series, std::size_t buckets);
// The same from x and y held elsewhere, without copying them first (a 1e7-sample record).
PlotSeries DecimatedSeries(std::string label, const std::vector<double>& x,
                           const std::vector<double>& y, std::size_t buckets);

enum class ColourMap { kViridis, kTurbo, kJet, kGrey };  // kGrey: black (low) to white

struct FieldOverlay {
  std::string title;
  std::string label;  // colour bar label with unit, e.g. "e_yy (-)"
  int width = 0;      // background size, px
  int height = 0;
  std::vector<double> background;  // width*height grey values, row-major; empty: white
  // The field on a regular grid of points: point (i, j) sits at pixel
  // (origin_x + i*step, origin_y + j*step) and covers the step x step square around it.
  int field_cols = 0;
  int field_rows = 0;
  double origin_x = 0.0;      // px
  double origin_y = 0.0;      // px
  double step = 1.0;          // px
  std::vector<double> field;  // field_cols*field_rows, row-major; NaN: no data
  std::optional<double> min;  // colour limits; default: 1st and 99th percentile
  std::optional<double> max;
  double alpha = 0.65;  // opacity of the field over the image
  ColourMap map = ColourMap::kTurbo;
};

// Draws the field over the image with a labelled colour bar.
void WriteFieldOverlay(const FieldOverlay& overlay, const std::filesystem::path& png);

// Particles seen along z: each a filled circle coloured by its value (a DEM disc's damage).
struct ParticleMap {
  std::string title;
  std::string label;                        // colour bar label with unit
  std::vector<double> x, y, radius, value;  // m, m, m, any; NaN values are not drawn
  // Optional, one per particle: non-zero ones get a yellow dot of half their radius on top
  // (e.g. a grain map's boundary particles).
  std::vector<std::uint8_t> marked;
  double min = 0.0, max = 1.0;  // colour limits
  int width_px = 800;           // picture width; the height follows the aspect
  ColourMap map = ColourMap::kTurbo;
};

void WriteParticleMap(const ParticleMap& map, const std::filesystem::path& png);

// A report page: the PNG figures `panels`, each scaled to `panel_width` px, in rows of `columns`
// under `title`. RuntimeFailure when a figure cannot be read.
void WritePage(const std::string& title, const std::vector<std::filesystem::path>& panels,
               int columns, int panel_width, const std::filesystem::path& png);

}  // namespace rocklab::core
