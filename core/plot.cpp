#include "core/plot.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/png.hpp"

extern char** environ;

namespace rocklab::core {

namespace {

// A gnuplot single-quoted string: quotes doubled, line breaks dropped.
std::string Quote(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (c != '\n' && c != '\r') {
      out += c;
    }
  }
  return out + "'";
}

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "NaN"; }

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `program script`, stdout and stderr to `log`; returns the exit status (-1: not started).
int RunProgram(const std::string& program, const std::filesystem::path& script,
               const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::string script_arg = script.string();
  std::string program_arg = program;
  char* argv[] = {program_arg.data(), script_arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string GnuplotScript(const LinePlot& plot, const std::filesystem::path& output) {
  std::string s;
  s += fmt::format("set terminal pngcairo size {},{} noenhanced font 'Sans,11' linewidth 1.5\n",
                   plot.width_px, plot.height_px);
  s += "set output " + Quote(output.string()) + "\n";
  s += "set datafile missing 'NaN'\n";
  if (!plot.title.empty()) s += "set title " + Quote(plot.title) + "\n";
  if (!plot.x_label.empty()) s += "set xlabel " + Quote(plot.x_label) + "\n";
  if (!plot.y_label.empty()) s += "set ylabel " + Quote(plot.y_label) + "\n";
  const bool right = std::any_of(plot.series.begin(), plot.series.end(),
                                 [](const PlotSeries& p) { return p.right_axis; });
  if (right) {
    s += "set y2tics\nset ytics nomirror\n";
    if (!plot.y2_label.empty()) s += "set y2label " + Quote(plot.y2_label) + "\n";
  }
  s += "set grid lc rgb '#d0d0d0'\nset key top right box opaque\nset mxtics\nset mytics\n";
  if (plot.log_x) s += "set logscale x\n";
  if (plot.log_y) s += "set logscale y\n";
  if (plot.x_range)
    s += fmt::format("set xrange [{}:{}]\n", Num(plot.x_range->first), Num(plot.x_range->second));
  if (plot.y_range)
    s += fmt::format("set yrange [{}:{}]\n", Num(plot.y_range->first), Num(plot.y_range->second));
  for (std::size_t b = 0; b < plot.bands.size(); ++b) {
    const PlotBand& band = plot.bands[b];
    s += fmt::format(
        "set object rect from {}, graph 0 to {}, graph 1 fc rgb '#e8e8e8' fs solid 0.6 noborder "
        "behind\n",
        Num(band.x0), Num(band.x1));
    if (!band.label.empty()) {
      // Staggered heights keep the labels of neighbouring bands apart.
      s += fmt::format("set label {} at {}, graph {} left tc rgb '#606060'\n", Quote(band.label),
                       Num(band.x0), 0.04 + 0.05 * static_cast<double>(b % 3));
    }
  }
  for (const auto& m : plot.markers) {
    s += fmt::format(
        "set arrow from {}, graph 0 to {}, graph 1 nohead dt 2 lw 1.5 lc rgb '#444444'\n", Num(m.x),
        Num(m.x));
    if (!m.label.empty()) {
      s += fmt::format("set label {} at {}, graph 0.96 left offset 0.5,0 tc rgb '#444444'\n",
                       Quote(m.label), Num(m.x));
    }
  }
  // Inline data blocks: one per series.
  std::vector<std::string> clauses;
  std::size_t colour_index = 0;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries reduced = Decimate(plot.series[i], static_cast<std::size_t>(plot.width_px));
    s += fmt::format("$d{} << EOD\n", i);
    // A point with NaN is a blank line: gnuplot breaks the line there (a missing value alone
    // would be skipped and the line drawn across it).
    for (std::size_t k = 0; k < reduced.x.size(); ++k) {
      s += std::isfinite(reduced.x[k]) && std::isfinite(reduced.y[k])
               ? Num(reduced.x[k]) + " " + Num(reduced.y[k]) + "\n"
               : "\n";
    }
    s += "EOD\n";
    const std::string colour = reduced.colour.empty()
                                   ? kSeriesColours[colour_index++ % kSeriesColours.size()]
                                   : reduced.colour;
    const char* with = reduced.style == SeriesStyle::kLines    ? "lines lw 1.2"
                       : reduced.style == SeriesStyle::kPoints ? "points pt 7 ps 0.6"
                                                               : "linespoints lw 1.2 pt 7 ps 0.6";
    clauses.push_back(fmt::format("$d{} using 1:2 {} with {} lc rgb '{}' title {}", i,
                                  reduced.right_axis ? "axes x1y2" : "axes x1y1", with, colour,
                                  reduced.label.empty() ? "''" : Quote(reduced.label)));
  }
  if (clauses.empty()) {
    s += "set key off\nplot NaN notitle\n";
  } else {
    s += "plot ";
    for (std::size_t i = 0; i < clauses.size(); ++i) s += (i ? ", \\\n     " : "") + clauses[i];
    s += "\n";
  }
  s += "unset output\n";
  return s;
}

}  // namespace

std::vector<double> Scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] * k;
  return out;
}

PlotSeries Series(std::string label, std::vector<double> x, std::vector<double> y,
                  SeriesStyle style, bool right_axis) {
  PlotSeries s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = style;
  s.right_axis = right_axis;
  return s;
}

PlotSeries Decimate(const PlotSeries& series, std::size_t buckets) {
  const std::size_t n = std::min(series.x.size(), series.y.size());
  if (buckets == 0 || n <= 2 * buckets) return series;
  PlotSeries out = DecimatedSeries(series.label, series.x, series.y, buckets);
  out.style = series.style;
  out.colour = series.colour;
  out.right_axis = series.right_axis;
  return out;
}

PlotSeries DecimatedSeries(std::string label, const std::vector<double>& x,
                           const std::vector<double>& y, std::size_t buckets) {
  PlotSeries out;
  out.label = std::move(label);
  const std::size_t n = std::min(x.size(), y.size());
  if (buckets == 0 || n <= 2 * buckets) {
    out.x.assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    out.y.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    return out;
  }
  out.x.reserve(2 * buckets + 2);
  out.y.reserve(2 * buckets + 2);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * n / buckets;
    const std::size_t end = (b + 1) * n / buckets;
    std::size_t lo = begin;
    std::size_t hi = begin;
    bool gap = false;
    for (std::size_t k = begin; k < end; ++k) {
      if (!std::isfinite(y[k])) {
        gap = true;
        continue;
      }
      if (!std::isfinite(y[lo]) || y[k] < y[lo]) lo = k;
      if (!std::isfinite(y[hi]) || y[k] > y[hi]) hi = k;
    }
    for (std::size_t k : {std::min(lo, hi), std::max(lo, hi)}) {
      out.x.push_back(x[k]);
      out.y.push_back(y[k]);
    }
    if (gap) {
      out.x.push_back(x[end - 1]);
      out.y.push_back(std::nan(""));
    }
  }
  return out;
}

void WriteLinePlot(const LinePlot& plot, const std::filesystem::path& png) {
  for (const auto& s : plot.series) {
    ROCKLAB_CHECK(s.x.size() == s.y.size(), fmt::format("series '{}' has {} x and {} y values",
                                                        s.label, s.x.size(), s.y.size()));
  }
  const char* env = std::getenv("ROCKLAB_GNUPLOT");
  const std::string program = (env != nullptr && *env != '\0') ? env : "gnuplot";
  AtomicFile image(png);
  AtomicFile script(png.string() + ".gp");
  AtomicFile log(png.string() + ".log");
  {
    std::ofstream out(script.temp_path());
    out << GnuplotScript(plot, image.temp_path());
    if (!out)
      throw RuntimeFailure(fmt::format("cannot write the plot script for {}", png.string()));
  }
  const int status = RunProgram(program, script.temp_path(), log.temp_path());
  if (status == -1) {
    throw RuntimeFailure(fmt::format(
        "cannot run '{}' to draw {}: install gnuplot (apt-get install gnuplot-nox) or set "
        "ROCKLAB_GNUPLOT",
        program, png.string()));
  }
  if (status != 0 || !std::filesystem::exists(image.temp_path())) {
    throw RuntimeFailure(fmt::format("gnuplot failed (status {}) drawing {}: {}", status,
                                     png.string(), ReadAll(log.temp_path())));
  }
  image.Commit();
}

namespace {

// Encodes the picture as PNG and writes it atomically.
void WritePng(const cv::Mat& picture, const std::filesystem::path& png) {
  const PngPicture p{picture.data,
                     picture.cols,
                     picture.rows,
                     picture.channels(),
                     picture.depth() == CV_16U ? 16 : 8,
                     picture.step[0]};
  WriteFileAtomic(png, EncodePng(p, PngCompression::kSmall));
}

cv::ColormapTypes ToOpenCv(ColourMap map) {
  switch (map) {
    case ColourMap::kViridis:
      return cv::COLORMAP_VIRIDIS;
    case ColourMap::kJet:
      return cv::COLORMAP_JET;
    case ColourMap::kTurbo:
    case ColourMap::kGrey:
      break;
  }
  return cv::COLORMAP_TURBO;
}

// The 256-entry BGR lookup table of a colour map.
cv::Mat ColourTable(ColourMap map) {
  cv::Mat levels(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) levels.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
  cv::Mat lut;
  if (map == ColourMap::kGrey) {
    cv::cvtColor(levels, lut, cv::COLOR_GRAY2BGR);
  } else {
    cv::applyColorMap(levels, lut, ToOpenCv(map));
  }
  return lut;
}

std::pair<double, double> Percentiles(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return {0.0, 1.0};
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
  };
  double lo = at(0.01);
  double hi = at(0.99);
  if (!(hi > lo)) {
    lo = values.front();
    hi = values.back();
  }
  if (!(hi > lo)) hi = lo + (lo == 0.0 ? 1.0 : std::abs(lo) * 1e-3);
  return {lo, hi};
}

// The picture with a title above and a labelled colour bar (lut over lo..hi) on its right,
// written atomically as PNG.
void WriteFramed(const cv::Mat& base, const std::string& title, const std::string& label,
                 const cv::Mat& lut, double lo, double hi, const std::filesystem::path& png) {
  // Small frames are enlarged (nearest neighbour) so the labels stay legible.
  const int scale = std::max(1, 640 / std::max(base.cols, base.rows));
  cv::Mat shown;
  cv::resize(base, shown, cv::Size(base.cols * scale, base.rows * scale), 0, 0, cv::INTER_NEAREST);
  constexpr int kTop = 40;
  constexpr int kRight = 150;
  constexpr int kPad = 10;
  cv::Mat canvas(shown.rows + kTop + kPad, shown.cols + kRight + kPad, CV_8UC3,
                 cv::Scalar(255, 255, 255));
  shown.copyTo(canvas(cv::Rect(kPad, kTop, shown.cols, shown.rows)));
  const cv::Scalar black(0, 0, 0);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  if (!title.empty()) cv::putText(canvas, title, {kPad, 26}, font, 0.7, black, 1, cv::LINE_AA);
  // Colour bar: high values on top.
  const int bar_x = kPad + shown.cols + 20;
  const int bar_w = 24;
  const int bar_h = shown.rows;
  for (int y = 0; y < bar_h; ++y) {
    const int level = 255 - static_cast<int>(std::lround(255.0 * y / std::max(1, bar_h - 1)));
    cv::line(canvas, {bar_x, kTop + y}, {bar_x + bar_w, kTop + y}, lut.at<cv::Vec3b>(0, level));
  }
  cv::rectangle(canvas, {bar_x, kTop}, {bar_x + bar_w, kTop + bar_h - 1}, black);
  constexpr int kTicks = 5;
  for (int t = 0; t < kTicks; ++t) {
    const double frac = static_cast<double>(t) / (kTicks - 1);
    const int y = kTop + static_cast<int>(std::lround((1.0 - frac) * (bar_h - 1)));
    cv::line(canvas, {bar_x + bar_w, y}, {bar_x + bar_w + 5, y}, black);
    cv::putText(canvas, fmt::format("{:.3g}", lo + frac * (hi - lo)), {bar_x + bar_w + 8, y + 5},
                font, 0.45, black, 1, cv::LINE_AA);
  }
  if (!label.empty()) {
    cv::putText(canvas, label, {bar_x - 10, kTop - 8}, font, 0.5, black, 1, cv::LINE_AA);
  }
  WritePng(canvas, png);
}

}  // namespace

void WritePage(const std::string& title, const std::vector<std::filesystem::path>& panels,
               int columns, int panel_width, const std::filesystem::path& png) {
  ROCKLAB_CHECK(!panels.empty() && columns > 0 && panel_width > 0,
                "a page needs panels, columns and a width");
  std::vector<cv::Mat> shown;
  for (const auto& panel : panels) {
    BgrImage read;
    try {
      read = ReadPngBgr(panel);
    } catch (const RuntimeFailure& e) {
      throw RuntimeFailure(fmt::format("the page {}: {}", png.string(), e.what()));
    }
    const cv::Mat picture(read.height, read.width, CV_8UC3, read.pixels.data());
    cv::Mat scaled;
    const double f = static_cast<double>(panel_width) / picture.cols;
    cv::resize(picture, scaled,
               cv::Size(panel_width, static_cast<int>(std::lround(picture.rows * f))), 0, 0,
               f < 1 ? cv::INTER_AREA : cv::INTER_CUBIC);
    shown.push_back(scaled);
  }
  constexpr int kTop = 50;
  constexpr int kPad = 10;
  const int rows = (static_cast<int>(shown.size()) + columns - 1) / columns;
  std::vector<int> row_height(static_cast<std::size_t>(rows), 0);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    int& h = row_height[k / static_cast<std::size_t>(columns)];
    h = std::max(h, shown[k].rows);
  }
  int height = kTop;
  for (const int h : row_height) height += h + kPad;
  cv::Mat page(height, columns * (panel_width + kPad) + kPad, CV_8UC3, cv::Scalar(255, 255, 255));
  int y = kTop;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) +
                            static_cast<std::size_t>(c);
      if (k >= shown.size()) break;
      shown[k].copyTo(
          page(cv::Rect(kPad + c * (panel_width + kPad), y, shown[k].cols, shown[k].rows)));
    }
    y += row_height[static_cast<std::size_t>(r)] + kPad;
  }
  cv::putText(page, title, {kPad, 34}, cv::FONT_HERSHEY_SIMPLEX, 0.9, cv::Scalar(0, 0, 0), 2,
              cv::LINE_AA);
  WritePng(page, png);
}

void WriteFieldOverlay(const FieldOverlay& o, const std::filesystem::path& png) {
  ROCKLAB_CHECK(o.width > 0 && o.height > 0, "field overlay needs an image size");
  ROCKLAB_CHECK(
      o.background.empty() || o.background.size() == static_cast<std::size_t>(o.width) * o.height,
      "background size does not match width*height");
  ROCKLAB_CHECK(o.field.size() == static_cast<std::size_t>(o.field_cols) * o.field_rows,
                "field size does not match field_cols*field_rows");
  // Grey background normalised to its own range.
  cv::Mat grey(o.height, o.width, CV_8UC1, cv::Scalar(255));
  if (!o.background.empty()) {
    cv::Mat bg(o.height, o.width, CV_64FC1, const_cast<double*>(o.background.data()));
    cv::normalize(bg, grey, 0, 255, cv::NORM_MINMAX, CV_8UC1);
  }
  cv::Mat base;
  cv::cvtColor(grey, base, cv::COLOR_GRAY2BGR);

  auto [auto_lo, auto_hi] = Percentiles(o.field);
  const double lo = o.min.value_or(auto_lo);
  const double hi = o.max.value_or(auto_hi);
  const double span = hi > lo ? hi - lo : 1.0;
  const cv::Mat lut = ColourTable(o.map);

  const double half = 0.5 * o.step;
  for (int j = 0; j < o.field_rows; ++j) {
    for (int i = 0; i < o.field_cols; ++i) {
      const double v = o.field[static_cast<std::size_t>(j) * o.field_cols + i];
      if (!std::isfinite(v)) continue;
      const int level = static_cast<int>(std::clamp((v - lo) / span, 0.0, 1.0) * 255.0 + 0.5);
      const cv::Vec3b& c = lut.at<cv::Vec3b>(0, level);
      const double cx = o.origin_x + i * o.step;
      const double cy = o.origin_y + j * o.step;
      const int x0 = std::max(0, static_cast<int>(std::floor(cx - half + 0.5)));
      const int x1 = std::min(o.width, static_cast<int>(std::floor(cx + half + 0.5)));
      const int y0 = std::max(0, static_cast<int>(std::floor(cy - half + 0.5)));
      const int y1 = std::min(o.height, static_cast<int>(std::floor(cy + half + 0.5)));
      for (int y = y0; y < std::max(y1, y0 + 1) && y < o.height; ++y) {
        for (int x = x0; x < std::max(x1, x0 + 1) && x < o.width; ++x) {
          cv::Vec3b& p = base.at<cv::Vec3b>(y, x);
          for (int k = 0; k < 3; ++k) {
            p[k] = static_cast<unsigned char>((1.0 - o.alpha) * p[k] + o.alpha * c[k] + 0.5);
          }
        }
      }
    }
  }

  WriteFramed(base, o.title, o.label, lut, lo, hi, png);
}

void WriteParticleMap(const ParticleMap& m, const std::filesystem::path& png) {
  const std::size_t n = m.x.size();
  ROCKLAB_CHECK(m.y.size() == n && m.radius.size() == n && m.value.size() == n,
                "particle map arrays differ in length");
  ROCKLAB_CHECK(m.width_px > 0, "particle map needs a width");
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    x0 = std::min(x0, m.x[k] - m.radius[k]);
    x1 = std::max(x1, m.x[k] + m.radius[k]);
    y0 = std::min(y0, m.y[k] - m.radius[k]);
    y1 = std::max(y1, m.y[k] + m.radius[k]);
  }
  if (n == 0) x0 = y0 = 0, x1 = y1 = 1;
  const double scale = m.width_px / std::max(x1 - x0, 1e-300);
  const int height = std::max(1, static_cast<int>(std::lround((y1 - y0) * scale)));
  ROCKLAB_CHECK(m.marked.empty() || m.marked.size() == n, "particle map marks differ in length");
  cv::Mat base(height, m.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Mat lut = ColourTable(m.map);
  const double span = m.max > m.min ? m.max - m.min : 1.0;
  // Lowest values first, so the highest stay on top where particles hide each other.
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&m](std::size_t a, std::size_t b) { return m.value[a] < m.value[b]; });
  constexpr int kShift = 4;  // sub-pixel centres
  for (const std::size_t k : order) {
    const double v = m.value[k];
    if (!std::isfinite(v)) continue;
    const int level = static_cast<int>(std::clamp((v - m.min) / span, 0.0, 1.0) * 255.0 + 0.5);
    const cv::Vec3b& c = lut.at<cv::Vec3b>(0, level);
    // y up in the picture.
    const cv::Point centre(static_cast<int>(std::lround((m.x[k] - x0) * scale * (1 << kShift))),
                           static_cast<int>(std::lround((y1 - m.y[k]) * scale * (1 << kShift))));
    const int r =
        std::max(1 << kShift, static_cast<int>(std::lround(m.radius[k] * scale * (1 << kShift))));
    cv::circle(base, centre, r, cv::Scalar(c[0], c[1], c[2]), cv::FILLED, cv::LINE_AA, kShift);
  }
  for (std::size_t k = 0; k < m.marked.size(); ++k) {
    if (m.marked[k] == 0 || !std::isfinite(m.value[k])) continue;
    const cv::Point centre(static_cast<int>(std::lround((m.x[k] - x0) * scale * (1 << kShift))),
                           static_cast<int>(std::lround((y1 - m.y[k]) * scale * (1 << kShift))));
    const int r =
        std::max(1 << (kShift - 1),
                 static_cast<int>(std::lround(0.5 * m.radius[k] * scale * (1 << kShift))));
    cv::circle(base, centre, r, cv::Scalar(0, 215, 255), cv::FILLED, cv::LINE_AA, kShift);
  }
  WriteFramed(base, m.title, m.label, lut, m.min, m.max, png);
}

}  // namespace rocklab::core
