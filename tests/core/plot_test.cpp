#include "core/plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::core {
namespace {

// Pixels within `tol` of an RGB colour given as "#rrggbb".
int CountColour(const cv::Mat& bgr, const std::string& hex, int tol = 40) {
  const int r = std::stoi(hex.substr(1, 2), nullptr, 16);
  const int g = std::stoi(hex.substr(3, 2), nullptr, 16);
  const int b = std::stoi(hex.substr(5, 2), nullptr, 16);
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - b) + std::abs(p[1] - g) + std::abs(p[2] - r) <= tol) ++n;
    }
  }
  return n;
}

TEST(LinePlot, WritesPngWithEverySeriesDrawn) {
  testing::TempDir dir;
  LinePlot plot;
  plot.title = "stress and strain rate";
  plot.x_label = "time (us)";
  plot.y_label = "stress (MPa)";
  plot.y2_label = "strain rate (1/s)";
  PlotSeries a;
  a.label = "sin";
  PlotSeries b;
  b.label = "cos";
  b.right_axis = true;
  for (int i = 0; i <= 400; ++i) {
    const double t = i * 0.05;
    a.x.push_back(t);
    a.y.push_back(std::sin(t));
    b.x.push_back(t);
    b.y.push_back(i == 200 ? std::nan("") : std::cos(t));  // a gap
  }
  plot.series = {a, b};
  plot.markers = {{10.0, "crack"}};
  plot.bands = {{2.0, 6.0, "incident"}};
  WriteLinePlot(plot, dir / "p.png");
  const cv::Mat img = cv::imread((dir / "p.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1000);
  EXPECT_EQ(img.rows, 650);
  // Each series leaves hundreds of pixels of its own colour.
  EXPECT_GT(CountColour(img, kSeriesColours[0]), 500);
  EXPECT_GT(CountColour(img, kSeriesColours[1]), 500);
  // Only the PNG is left: script and log were temporary.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(LinePlot, MissingGnuplotIsRuntimeFailureAndNoFile) {
  testing::TempDir dir;
  ::setenv("ROCKLAB_GNUPLOT", "/nonexistent/gnuplot", 1);
  LinePlot plot;
  PlotSeries line;
  line.x = {0, 1};
  line.y = {0, 1};
  plot.series = {line};
  EXPECT_THROW(WriteLinePlot(plot, dir / "p.png"), RuntimeFailure);
  ::unsetenv("ROCKLAB_GNUPLOT");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Decimate, KeepsEveryExtremeOfALongSignal) {
  PlotSeries s;
  for (int i = 0; i < 1000000; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 123457 ? 50.0 : (i == 777777 ? -40.0 : std::sin(i * 1e-3)));
  }
  const PlotSeries d = Decimate(s, 1000);
  EXPECT_LE(d.x.size(), 2000u);
  EXPECT_DOUBLE_EQ(*std::max_element(d.y.begin(), d.y.end()), 50.0);
  EXPECT_DOUBLE_EQ(*std::min_element(d.y.begin(), d.y.end()), -40.0);
  EXPECT_TRUE(std::is_sorted(d.x.begin(), d.x.end()));
}

TEST(FieldOverlay, DrawsFieldOverImageWithColourBar) {
  testing::TempDir dir;
  FieldOverlay o;
  o.title = "e_yy frame 12";
  o.label = "e_yy (-)";
  o.width = 128;
  o.height = 96;
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) o.background.push_back(((x / 4 + y / 4) % 2) * 200.0);
  }
  o.field_cols = 10;
  o.field_rows = 6;
  o.origin_x = 20;
  o.origin_y = 20;
  o.step = 8;
  for (int j = 0; j < o.field_rows; ++j) {
    for (int i = 0; i < o.field_cols; ++i)
      o.field.push_back(j == 0 && i == 0 ? std::nan("") : i * 1e-3);
  }
  WriteFieldOverlay(o, dir / "f.png");
  const cv::Mat img = cv::imread((dir / "f.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const int scale = 640 / 128;  // small frames are enlarged
  EXPECT_EQ(img.cols, 128 * scale + 160);
  EXPECT_EQ(img.rows, 96 * scale + 50);
  // Saturated colour (field or bar) covers a good part of the picture; the plain checkerboard
  // background alone has none.
  int coloured = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
      if (spread > 60) ++coloured;
    }
  }
  EXPECT_GT(coloured, 10 * 6 * 8 * 8 * scale * scale / 2);
}

}  // namespace
}  // namespace rocklab::core
