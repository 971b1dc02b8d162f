// The record's checks of shpb::Reduce: clipped gauges, the spread of several gauges on a bar,
// the polarity and the order of the columns.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "shpb/reduce_detail.hpp"

namespace rocklab::shpb::detail {

namespace {

// Whether the longest run at `level` in [from, to) is a recorder's limit and not the signal's own
// flat top. A noisy record cannot hold a flat top but at a limit. A noise-free one (a virtual or
// a filtered record) can: there a limit cuts the pulse while it still rises, so the last step
// before the run is a good part of the window's steepest, while a top of its own is reached with
// a vanishing slope (a raised-cosine rise of N samples ends with pi / 2N of its steepest step).
bool CutByLimit(const std::vector<double>& raw, std::size_t from, std::size_t to, double level) {
  const std::size_t quiet = std::min<std::size_t>(from, 256);
  const bool noisy = std::any_of(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(quiet),
                                 [&](double v) { return v != raw.front(); });
  if (noisy || quiet == 0) return true;
  double steepest = 0.0, onto = 0.0;
  std::size_t run = 0, best = 0, start = 0;
  for (std::size_t i = std::max<std::size_t>(from, 1); i < to; ++i) {
    steepest = std::max(steepest, std::abs(raw[i] - raw[i - 1]));
    if (raw[i] != level) {
      run = 0;
      continue;
    }
    if (run++ == 0) start = i;
    if (run > best && start >= 2) {
      best = run;
      // The approach's last whole step (the step onto the limit is a random part of one).
      onto = std::abs(raw[start - 1] - raw[start - 2]);
    }
  }
  return onto > 0.1 * steepest;
}

// Whether `window` ([from, to), "incident", "reflected" or "transmitted") of gauge g is clipped:
// samples at or beyond its recorder limit, or (without one) a run at the record's extreme that a
// limit cut.
std::optional<ClipFinding> FindClipping(const Context& c, std::size_t k, std::size_t from,
                                        std::size_t to, const char* window) {
  const GaugeSignal& g = c.record.gauges[k];
  const std::vector<double>& raw = g.raw;
  const std::string channel =
      g.named ? fmt::format("{} pulse on the {} gauge '{}'", window, core::EnumToString(g.bar),
                            g.column)
      : g.bar == BarSide::kIncident && std::string_view(window) == "reflected"
          ? "reflected (incident channel) signal"
          : fmt::format("{} signal", window);
  to = std::min(to, raw.size());
  // The samples of [from, to) at or beyond a limit: how many, and the first.
  const auto beyond = [&](auto&& clipped) {
    std::pair<std::size_t, std::size_t> found{0, to};
    for (std::size_t i = from; i < to; ++i) {
      if (!clipped(raw[i])) continue;
      ++found.first;
      found.second = std::min(found.second, i);
    }
    return found;
  };
  if (g.clip_level) {
    const auto [count, first] = beyond([&](double v) { return std::abs(v) >= *g.clip_level; });
    if (count == 0) return std::nullopt;
    return ClipFinding{
        k,
        fmt::format(
            "{} clipped: {} samples at or beyond the recorder limit {} {} from t = {:.2f} us",
            channel, count, *g.clip_level, c.record.raw_unit, c.Us(first)),
        "a recorder range that holds the whole pulse",
        g.named ? "signals.gauge.clip_level" : "signals.clip_level"};
  }
  if (g.range_low || g.range_high) {
    const auto [count, first] = beyond([&](double v) {
      return (g.range_high && v >= *g.range_high) || (g.range_low && v <= *g.range_low);
    });
    if (count == 0) return std::nullopt;
    return ClipFinding{
        k,
        fmt::format("{} clipped: {} samples at the edge of the recorder's range [{:.4g}, {:.4g}] "
                    "{} (from the file's header) from t = {:.2f} us",
                    channel, count, g.range_low.value_or(-INFINITY),
                    g.range_high.value_or(INFINITY), c.record.raw_unit, c.Us(first)),
        "a recorder range that holds the whole pulse (a larger volts/div)", ""};
  }
  const std::size_t length = to - from;
  const std::size_t limit = std::max<std::size_t>(8, length / 50);
  const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
  for (double level : {*hi, *lo}) {
    const std::size_t run = LongestRunAt(raw, from, to, level);
    if (run >= limit && level != 0.0 && CutByLimit(raw, from, to, level)) {
      return ClipFinding{k,
                         fmt::format("{} clipped: {} consecutive samples sit at {} {}, the extreme "
                                     "of the record, inside the pulse window",
                                     channel, run, level, c.record.raw_unit),
                         "a recorder range that holds the whole pulse (if this flat top is real, "
                         "set signals.clip_level above it)",
                         ""};
    }
  }
  return std::nullopt;
}

}  // namespace

// Every averaged gauge's pulse windows checked for clipping; the first finding of each gauge.
std::vector<ClipFinding> FindClippedGauges(const Context& c, std::size_t begin, std::size_t end,
                                           std::size_t r_start, std::size_t t_start,
                                           std::size_t length) {
  std::vector<ClipFinding> found;
  for (std::size_t k = 0; k < c.record.gauges.size(); ++k) {
    const GaugeSignal& g = c.record.gauges[k];
    if (!g.Averaged()) continue;
    std::optional<ClipFinding> f;
    if (g.bar == BarSide::kIncident) {
      f = FindClipping(c, k, begin, end, "incident");
      if (!f) f = FindClipping(c, k, r_start, r_start + length, "reflected");
    } else {
      f = FindClipping(c, k, t_start, t_start + length, "transmitted");
    }
    if (f) found.push_back(std::move(*f));
  }
  return found;
}

// Several gauges on a bar: each one's pulse peak in the bar's window [from, to) (its own
// pre-trigger mean removed), and the spread, the largest RMS departure of a gauge in the average
// from that average over the window, over the average's peak. Above the tolerance it is warned,
// naming the gauge farthest from the others' median peak.
void GaugeSpread(const Context& c, BarSide bar, std::size_t pre, std::size_t from, std::size_t to,
                 ReduceResult& r) {
  const BarRecord& rec = c.record;
  const std::vector<double>& mean = bar == BarSide::kIncident ? rec.incident : rec.transmitted;
  const double mean_level = MeasureBaseline(mean, pre).level;
  double mean_peak = 0.0;
  for (std::size_t i = from; i < to; ++i)
    mean_peak = std::max(mean_peak, std::abs(mean[i] - mean_level));
  double spread = 0.0;
  std::vector<double> peaks;
  std::vector<std::string> names;
  for (const GaugeSignal& g : rec.gauges) {
    if (g.bar != bar) continue;
    const double level = MeasureBaseline(g.strain, pre).level;
    double peak = 0.0, sq = 0.0;
    for (std::size_t i = from; i < to; ++i) {
      peak = std::max(peak, g.strain[i] - level);
      const double d = (g.strain[i] - level) - (mean[i] - mean_level);
      sq += d * d;
    }
    r.gauges.push_back({g.column, bar, g.use, g.dropped, peak});
    if (!g.Averaged()) continue;
    spread =
        std::max(spread, std::sqrt(sq / static_cast<double>(std::max<std::size_t>(1, to - from))));
    peaks.push_back(peak);
    names.push_back(g.column);
  }
  if (peaks.size() < 2 || !(mean_peak > 0)) return;
  const double relative = spread / mean_peak;
  (bar == BarSide::kIncident ? r.gauge_spread_incident : r.gauge_spread_transmitted) = relative;
  if (relative <= c.config.analysis.gauge_spread_tolerance) return;
  std::vector<double> sorted = peaks;
  std::sort(sorted.begin(), sorted.end());
  const double median = 0.5 * (sorted[(sorted.size() - 1) / 2] + sorted[sorted.size() / 2]);
  // Of two, the lower (a gauge that lost its bond reads low); of more, the odd one out.
  std::size_t worst = 0;
  for (std::size_t k = 1; k < peaks.size(); ++k) {
    const bool further = peaks.size() == 2
                             ? peaks[k] < peaks[worst]
                             : std::abs(peaks[k] - median) > std::abs(peaks[worst] - median);
    if (further) worst = k;
  }
  r.warnings.push_back(fmt::format(
      "the {} bar's gauges disagree by {:.1f} % of the pulse (tolerance {:.1f} %): '{}' peaks at "
      "{:.3g} against a median of {:.3g}; "
      "a loose or misread gauge? (leave it out with use = false in its [[signals.gauge]])",
      core::EnumToString(bar), 100 * relative, 100 * c.config.analysis.gauge_spread_tolerance,
      names[worst], peaks[worst], median));
}

namespace {

// The first sustained excursion of `v` from `level`: 5 samples in a row beyond half the largest
// departure (a single spike is not one); its index and sign, or nullopt for a flat record.
std::optional<std::pair<std::size_t, double>> FirstExcursion(const std::vector<double>& v,
                                                             double level) {
  double largest = 0.0;
  for (const double x : v) largest = std::max(largest, std::abs(x - level));
  if (!(largest > 0)) return std::nullopt;
  std::size_t run = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    run = std::abs(v[i] - level) > 0.5 * largest ? run + 1 : 0;
    if (run == 5) return std::pair{i - 4, v[i] - level > 0 ? 1.0 : -1.0};
  }
  return std::nullopt;
}

}  // namespace

// A compression record's incident gauge sees the compressive incident pulse first, before the
// transmitted gauge sees anything: a tensile first pulse is reversed polarity, a transmitted
// channel that moves first is a swapped pair of columns.
void CheckPolarityAndOrder(const Context& c, const Baseline& incident, std::size_t baseline_count) {
  const auto first_i = FirstExcursion(c.record.incident, incident.level);
  if (first_i && first_i->second < 0) {
    c.Bad(
        fmt::format("the incident gauge's first pulse (at t = {:.2f} us) is tensile: the polarity "
                    "is reversed",
                    c.Us(first_i->first)),
        fmt::format("signals.compression_positive = {} (the file's compression has the other sign)",
                    c.config.signals.compression_positive ? "false" : "true"),
        "signals.compression_positive");
  }
  const Baseline tr = MeasureBaseline(c.record.transmitted, baseline_count);
  const auto first_t = FirstExcursion(c.record.transmitted, tr.level);
  if (first_i && first_t && first_t->first + 5 < first_i->first) {
    c.Bad(fmt::format("the column '{}' moves at t = {:.2f} us, before the incident column '{}' at "
                      "{:.2f} us: the columns look swapped",
                      c.config.signals.transmitted_column, c.Us(first_t->first),
                      c.config.signals.incident_column, c.Us(first_i->first)),
          "signals.incident_column and signals.transmitted_column the other way round",
          "signals.incident_column");
  }
}

}  // namespace rocklab::shpb::detail
