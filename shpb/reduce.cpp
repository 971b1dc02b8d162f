#include "shpb/reduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

#include "core/error.hpp"
#include "shpb/dispersion.hpp"
#include "shpb/pochhammer_chree.hpp"
#include "shpb/pulse.hpp"

namespace rocklab::shpb {

namespace {

constexpr std::size_t kMinBaseline = 16;

struct Context {
  const ShpbConfig& config;
  const BarRecord& record;

  [[noreturn]] void Bad(std::string what, std::string expected, std::string key = {}) const {
    throw core::InputError(core::Error{core::Location{record.source, 0, 0, std::move(key)},
                                       std::move(what), std::move(expected)});
  }
  double Us(std::size_t i) const { return record.Time(i) * 1e6; }
  std::size_t Index(double t) const {
    return static_cast<std::size_t>(std::max(0.0, std::round((t - record.t0) / record.dt)));
  }
};

std::vector<double> Minus(const std::vector<double>& v, double level) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] - level;
  return out;
}

// Cosine ramps over the first `a` and last `b` samples, so a segment starts and ends at zero.
void Taper(std::vector<double>& s, std::size_t a, std::size_t b) {
  for (std::size_t k = 0; k < a && k < s.size(); ++k) {
    s[k] *=
        0.5 * (1.0 - std::cos(std::numbers::pi * static_cast<double>(k) / static_cast<double>(a)));
  }
  for (std::size_t k = 0; k < b && k < s.size(); ++k) {
    s[s.size() - 1 - k] *=
        0.5 * (1.0 - std::cos(std::numbers::pi * static_cast<double>(k) / static_cast<double>(b)));
  }
}

// The face wave from the gauge samples [start, start + length) of `channel`, with pads of up to
// `pad_before` and `pad_after` samples of context, moved by `distance` and re-sampled on a grid
// `grid_shift_samples` away.
std::vector<double> FaceWave(const std::vector<double>& channel, std::size_t start,
                             std::size_t length, std::size_t pad_before, std::size_t pad_after,
                             double distance, double grid_shift_samples, double dt,
                             const BarWave& bar, ModeShape shape = ModeShape::kNone) {
  pad_before = std::min(pad_before, start);
  pad_after = std::min(pad_after, channel.size() - (start + length));
  std::vector<double> segment(
      channel.begin() + static_cast<std::ptrdiff_t>(start - pad_before),
      channel.begin() + static_cast<std::ptrdiff_t>(start + length + pad_after));
  Taper(segment, pad_before, pad_after);
  const std::vector<double> moved =
      Propagate(segment, dt, distance, grid_shift_samples * dt, bar, shape);
  return {moved.begin() + static_cast<std::ptrdiff_t>(pad_before),
          moved.begin() + static_cast<std::ptrdiff_t>(pad_before + length)};
}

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

// A clipped pulse on one gauge: what the message says, and the key to look at.
struct ClipFinding {
  std::size_t gauge = 0;
  std::string what, expected, key;
};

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

// The loading branch [a, ip]: the stress at or above half its peak up to the peak. Its mean
// strain rate is the rate rock labs report; its mean F1/F2 says whether the specimen was in
// equilibrium while it was loaded (a warning when not).
void LoadingBranch(const AnalysisOptions& analysis, std::size_t ip, ReduceResult& r) {
  std::size_t a = ip;
  while (a > 0 && r.stress[a - 1] >= 0.5 * r.stress[ip]) --a;
  double rate = 0.0, ratio = 0.0;
  std::size_t ratios = 0;
  for (std::size_t j = a; j <= ip; ++j) {
    rate += r.strain_rate[j];
    if (r.back_force[j] > 0.05 * r.back_force[ip] && r.back_force[ip] > 0) {
      ratio += r.front_force[j] / r.back_force[j];
      ++ratios;
    }
  }
  r.loading_start = r.time[a];
  r.strain_rate_mean_loading = rate / static_cast<double>(ip - a + 1);
  r.equilibrium_ratio_loading = ratios > 0 ? ratio / static_cast<double>(ratios) : 0.0;
  r.equilibrium_ok =
      ratios > 0 && std::abs(r.equilibrium_ratio_loading - 1.0) <= analysis.equilibrium_tolerance;
  if (!r.equilibrium_ok) {
    r.warnings.push_back(
        fmt::format("the specimen is not in equilibrium while loaded: F1/F2 averages {:.3g} from "
                    "half the peak to the peak (tolerance "
                    "+-{:.2g}); the 1-wave stress reads the back face only (check the pulse "
                    "windows, the gauge distances and the bars)",
                    r.equilibrium_ratio_loading, analysis.equilibrium_tolerance));
  }
}

}  // namespace

std::pair<std::size_t, std::size_t> PeakWindow(std::span<const double> v) {
  // A running mean sees through the noise: its largest value centres the window, and where it
  // falls below 95 % of that value a low-order polynomial stops being a good model of the top.
  const std::size_t n = v.size();
  const std::size_t m = std::max<std::size_t>(1, n / 200);
  std::vector<double> mean(n);
  double sum = 0;
  std::size_t a = 0, b = 0;
  for (std::size_t j = 0; j < n; ++j) {
    while (b < std::min(n, j + m + 1)) sum += v[b++];
    while (a + m < j) sum -= v[a++];
    mean[j] = sum / static_cast<double>(b - a);
  }
  const auto centre =
      static_cast<std::size_t>(std::max_element(mean.begin(), mean.end()) - mean.begin());
  const double top = mean[centre];
  std::size_t left = 0;
  while (left < centre && mean[centre - left - 1] >= 0.95 * top) ++left;
  std::size_t right = 0;
  while (centre + right + 1 < n && mean[centre + right + 1] >= 0.95 * top) ++right;
  return {centre,
          std::clamp<std::size_t>(std::min(left, right), 3, std::max<std::size_t>(3, n / 10))};
}

PeakEstimate RefinePeak(std::span<const double> v, std::size_t ip, std::size_t half_width) {
  PeakEstimate raw{static_cast<double>(ip), v[ip]};
  if (ip < half_width || ip + half_width >= v.size() || half_width < 3) return raw;
  // Least-squares quartic in x = (j - ip) / half_width on [-1, 1] (normal equations, solved by
  // Gaussian elimination with partial pivoting): a quartic follows both sharp and flat tops.
  constexpr int kTerms = 5;
  double a[kTerms][kTerms + 1] = {};
  const auto h = static_cast<std::ptrdiff_t>(half_width);
  for (std::ptrdiff_t u = -h; u <= h; ++u) {
    const double x = static_cast<double>(u) / static_cast<double>(h);
    const double y = v[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(ip) + u)];
    double p[kTerms] = {1, x, x * x, x * x * x, x * x * x * x};
    for (int r = 0; r < kTerms; ++r) {
      for (int c = 0; c < kTerms; ++c) a[r][c] += p[r] * p[c];
      a[r][kTerms] += p[r] * y;
    }
  }
  for (int col = 0; col < kTerms; ++col) {
    int pivot = col;
    for (int r = col + 1; r < kTerms; ++r) {
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    }
    std::swap(a[col], a[pivot]);
    for (int r = 0; r < kTerms; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c <= kTerms; ++c) a[r][c] -= f * a[col][c];
    }
  }
  double coef[kTerms];
  for (int r = 0; r < kTerms; ++r) coef[r] = a[r][kTerms] / a[r][r];
  const auto poly = [&](double x) {
    return coef[0] + x * (coef[1] + x * (coef[2] + x * (coef[3] + x * coef[4])));
  };
  // The polynomial's largest value on [-1, 1], on a fine grid refined by golden-section search.
  double best_x = 0.0;
  double best = poly(0.0);
  for (int k = -200; k <= 200; ++k) {
    const double x = k / 200.0;
    if (poly(x) > best) {
      best = poly(x);
      best_x = x;
    }
  }
  double lo = std::max(-1.0, best_x - 0.01), hi = std::min(1.0, best_x + 0.01);
  for (int it = 0; it < 40; ++it) {
    const double m1 = hi - 0.618 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
    if (poly(m1) < poly(m2)) {
      lo = m1;
    } else {
      hi = m2;
    }
  }
  best_x = 0.5 * (lo + hi);
  if (std::abs(best_x) > 0.95) return raw;  // the top is not inside the fitted range
  return {static_cast<double>(ip) + best_x * static_cast<double>(h), poly(best_x)};
}

std::pair<std::size_t, std::size_t> LongestPlateau(std::span<const double> rate, std::size_t last,
                                                   double fraction) {
  // Two-pointer sweep with monotone deques of the running maximum and minimum.
  std::size_t best_a = 0, best_b = 0;
  std::deque<std::size_t> hi, lo;
  std::size_t a = 0;
  last = std::min(last, rate.size() - 1);
  for (std::size_t b = 0; b <= last; ++b) {
    if (!(rate[b] > 0)) {
      hi.clear();
      lo.clear();
      a = b + 1;
      continue;
    }
    while (!hi.empty() && rate[hi.back()] <= rate[b]) hi.pop_back();
    while (!lo.empty() && rate[lo.back()] >= rate[b]) lo.pop_back();
    hi.push_back(b);
    lo.push_back(b);
    while (rate[lo.front()] < fraction * rate[hi.front()]) {
      ++a;
      if (hi.front() < a) hi.pop_front();
      if (lo.front() < a) lo.pop_front();
    }
    if (b + 1 - a > best_b - best_a) {
      best_a = a;
      best_b = b + 1;
    }
  }
  return {best_a, best_b};
}

namespace {

// W = E A c0 integral eps^2 dt of each face wave (trapezoidal, from the window's start), over the
// window and up to the (fractional) peak sample; the specimen's share W_i - W_r - W_t.
void WaveEnergies(const ShpbConfig& config, double dt, double peak, ReduceResult& r) {
  const BarOptions bar_i = config.bars.Incident(), bar_t = config.bars.Transmitted();
  const double k_i = bar_i.AxialStiffness() * bar_i.WaveSpeed() * dt;
  const double k_t = bar_t.AxialStiffness() * bar_t.WaveSpeed() * dt;
  // Sum of eps^2 over samples [0, upto], trapezoidal, the last part interval to the fractional
  // `upto` with eps linear in it (a peak a sample early or late moves a fast test's energy by %).
  const auto squares = [&](const std::vector<double>& e, double upto) {
    if (e.empty()) return 0.0;
    upto = std::clamp(upto, 0.0, static_cast<double>(e.size() - 1));
    const auto whole = static_cast<std::size_t>(upto);
    double sum = 0.0;
    for (std::size_t j = 1; j <= whole; ++j) sum += 0.5 * (e[j - 1] * e[j - 1] + e[j] * e[j]);
    const double f = upto - static_cast<double>(whole);
    if (f > 0.0) {
      const double at = (1.0 - f) * e[whole] + f * e[whole + 1];
      sum += 0.5 * f * (e[whole] * e[whole] + at * at);
    }
    return sum;
  };
  const double all = static_cast<double>(r.time.size());
  r.energy_incident = k_i * squares(r.incident, all);
  r.energy_reflected = k_i * squares(r.reflected, all);
  r.energy_transmitted = k_t * squares(r.transmitted, all);
  r.energy_absorbed = r.energy_incident - r.energy_reflected - r.energy_transmitted;
  r.energy_absorbed_to_peak = k_i * (squares(r.incident, peak) - squares(r.reflected, peak)) -
                              k_t * squares(r.transmitted, peak);
  r.specific_energy_to_peak = r.energy_absorbed_to_peak / config.specimen.Volume();
}

// A pulse shaper's tail: the incident pulse, detected to where it falls below the threshold,
// still runs when its reflection returns to the gauge (n_r samples after `begin`). When it is a
// tail by then (below half the pulse's peak over the last tenth before the return), the window
// ends at the return, and a note says how much of the pulse was left; else `end` stays and the
// overlap is refused by the caller.
std::size_t TailCut(const Context& c, const std::vector<double>& inc, std::size_t begin,
                    std::size_t end, std::size_t n_r, ReduceResult& r) {
  double peak = 0.0, late = 0.0;
  for (std::size_t i = begin; i < end; ++i) peak = std::max(peak, inc[i]);
  for (std::size_t i = begin + n_r - n_r / 10; i < begin + n_r; ++i)
    late = std::max(late, std::abs(inc[i]));
  if (!(late < 0.5 * peak)) return end;
  r.notes.push_back(
      fmt::format("the incident pulse's tail (up to {:.0f} % of its peak at t = {:.2f} us) runs on "
                  "past the return of "
                  "its reflection at {:.2f} us: the incident window ends there",
                  100 * late / peak, c.Us(begin + n_r - 1), c.Us(begin + n_r)));
  return begin + n_r;
}

// A pulse shaper's tail still on at the incident gauge when the reflection returns adds to the
// reflected pulse there. Its decay over the last tenth of the way before the return but the
// last quarter of it (where the reflection's foot may already show; all of it above 5 x noise
// and falling) is fitted by an exponential, A exp(-t / tau) in least squares on
// ln eps, and that continued under the reflected pulse is taken off a copy of the channel; empty
// when there is no such tail.
std::vector<double> WithoutIncidentTail(const Context& c, const std::vector<double>& inc,
                                        std::size_t begin, std::size_t r_start, double noise,
                                        ReduceResult& r) {
  const std::size_t m = std::max<std::size_t>(16, (r_start - begin) / 10);
  if (r_start < begin + 2 * m) return {};
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = r_start - m; i < r_start - m / 4; ++i) {
    if (!(inc[i] > 5.0 * noise)) return {};
    const double x = static_cast<double>(i) - static_cast<double>(r_start), y = std::log(inc[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double n = static_cast<double>(m - m / 4);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);  // ln eps per sample
  if (!(slope < 0)) return {};
  const double level = std::exp((sy - slope * sx) / n);  // the tail's value at r_start
  std::vector<double> out = inc;
  for (std::size_t i = r_start; i < out.size(); ++i)
    out[i] -= level * std::exp(slope * static_cast<double>(i - r_start));
  r.notes.push_back(
      fmt::format("the incident pulse's tail ({:.3g} at t = {:.2f} us, decaying over {:.3g} us) "
                  "runs under the reflected pulse: "
                  "its exponential fit is taken off it",
                  level, c.Us(r_start), -1e6 * c.record.dt / slope));
  return out;
}

// One pass of the reduction over the gauges the record averages; when some of them are clipped
// it stops there and returns them in `clipped`.
ReduceResult ReduceOnce(const ShpbConfig& config, const BarRecord& record,
                        std::vector<ClipFinding>& clipped) {
  const Context ctx{config, record};
  const AnalysisOptions& analysis = config.analysis;
  const std::size_t n = record.size();
  const double dt = record.dt;
  const BarOptions bar_i = config.bars.Incident(), bar_t = config.bars.Transmitted();
  const double c0 = bar_i.WaveSpeed();  // incident bar
  const double ct = bar_t.WaveSpeed();  // transmitted bar
  ReduceResult r;

  DetectOptions detect;
  detect.threshold_fraction = analysis.threshold_fraction;

  // Baseline: a rough one from the start of the record finds the pulse, whose foot then bounds
  // the pre-trigger part used for the real one.
  std::size_t baseline_count = std::max<std::size_t>(32, n / 20);
  if (analysis.baseline_duration > 0) {
    baseline_count = static_cast<std::size_t>(analysis.baseline_duration / dt);
    if (baseline_count < kMinBaseline || baseline_count >= n) {
      ctx.Bad(fmt::format("analysis.baseline_duration = {} s is {} samples",
                          analysis.baseline_duration, baseline_count),
              fmt::format("between {} samples and the record length", kMinBaseline),
              "analysis.baseline_duration");
    }
  }
  const Baseline rough = MeasureBaseline(record.incident, baseline_count);
  CheckPolarityAndOrder(ctx, rough, baseline_count);
  std::string reason;
  std::optional<Pulse> pulse =
      DetectPulse(Minus(record.incident, rough.level), 0, n, rough.noise, detect, reason);
  if (!pulse && !config.windows.incident) {
    ctx.Bad("no incident pulse found: " + reason,
            "a compressive incident pulse (check signals.compression_positive, the columns and the "
            "units)");
  }
  std::size_t begin = pulse ? pulse->begin : 0;
  if (config.windows.incident) begin = ctx.Index((*config.windows.incident)[0]);
  std::size_t pre = analysis.baseline_duration > 0
                        ? baseline_count
                        : (begin > 8 ? begin - std::max<std::size_t>(4, begin / 50) : 0);
  if (pre < kMinBaseline) {
    ctx.Bad(
        fmt::format("the incident pulse starts at t = {:.2f} us, {} samples into the record",
                    ctx.Us(begin), begin),
        fmt::format("a pre-trigger part of at least {} samples for the baseline", kMinBaseline));
  }
  if (pre > begin) {
    ctx.Bad(fmt::format("analysis.baseline_duration reaches t = {:.2f} us, past the incident pulse "
                        "start at {:.2f} us",
                        ctx.Us(pre), ctx.Us(begin)),
            "a baseline that ends before the pulse", "analysis.baseline_duration");
  }
  const Baseline bi = MeasureBaseline(record.incident, pre);
  const Baseline bt = MeasureBaseline(record.transmitted, pre);
  r.incident_noise = bi.noise;
  r.transmitted_noise = bt.noise;
  const std::vector<double> inc = Minus(record.incident, bi.level);
  const std::vector<double> tr = Minus(record.transmitted, bt.level);

  std::size_t end = 0;
  double onset_i = 0.0;
  if (config.windows.incident) {
    end = ctx.Index((*config.windows.incident)[1]);
    if (end <= begin + 8 || end > n) {
      ctx.Bad(fmt::format("windows.incident = [{}, {}] s", (*config.windows.incident)[0],
                          (*config.windows.incident)[1]),
              fmt::format("a window of more than 8 samples inside the record [{:.6g}, {:.6g}] s",
                          record.Time(0), record.Time(n - 1)),
              "windows.incident");
    }
    onset_i = static_cast<double>(begin);
  } else {
    pulse = DetectPulse(inc, 0, n, bi.noise, detect, reason);
    if (!pulse) ctx.Bad("no incident pulse found: " + reason, "a compressive incident pulse");
    // Start a little before the foot, so the window opens on a specimen at rest.
    const std::size_t margin = std::max<std::size_t>(8, pulse->length() / 20);
    begin = pulse->begin > pre + margin ? pulse->begin - margin : pre;
    end = pulse->end;
    onset_i = pulse->onset;
    if (end >= n) {
      ctx.Bad(fmt::format("the incident pulse is cut by the record end: it starts at t = {:.2f} us "
                          "and is still on "
                          "at the last sample ({:.2f} us)",
                          ctx.Us(begin), ctx.Us(n - 1)),
              "a record that holds the whole incident pulse");
    }
  }
  // Travel times between gauges and faces, in whole samples.
  const double li = config.gauges.incident_distance;
  const double lt = config.gauges.transmitted_distance;
  const auto n_i = static_cast<std::ptrdiff_t>(std::llround(li / (c0 * dt)));
  const auto n_r = static_cast<std::size_t>(std::llround(2.0 * li / (c0 * dt)));
  const auto n_t = static_cast<std::size_t>(std::llround((li / c0 + lt / ct) / dt));
  if (!config.windows.incident && n_r < end - begin) end = TailCut(ctx, inc, begin, end, n_r, r);
  const std::size_t length = end - begin;  // incident pulse, samples
  r.incident_window = {record.Time(begin), record.Time(end), record.Time(0) + onset_i * dt};

  if (n_r < length) {
    ctx.Bad(
        fmt::format("the reflected pulse returns to the incident gauge {:.1f} us after the "
                    "incident pulse starts, "
                    "before that {:.1f} us pulse has passed",
                    static_cast<double>(n_r) * dt * 1e6, static_cast<double>(length) * dt * 1e6),
        fmt::format("gauges.incident_distance of at least c0 x pulse length / 2 = {:.3f} m (or a "
                    "shorter striker)",
                    0.5 * c0 * static_cast<double>(length) * dt),
        "gauges.incident_distance");
  }
  std::size_t r_start = begin + n_r;
  std::size_t t_start = begin + n_t;
  const auto search_from = [&](std::size_t s) { return s > length / 4 ? s - length / 4 : 0; };
  const std::optional<double> onset_r =
      DetectOnset(inc, std::max(search_from(r_start), end), r_start + length / 2, bi.noise, detect);
  const std::optional<double> onset_t =
      DetectOnset(tr, search_from(t_start), t_start + length / 2, bt.noise, detect);
  if (analysis.alignment == Alignment::kOnset) {
    if (!onset_r || !onset_t) {
      ctx.Bad(
          "analysis.alignment = \"onset\" but the reflected or transmitted pulse has no clear "
          "onset",
          "alignment = \"geometry\", or pulses that rise clearly above the noise",
          "analysis.alignment");
    }
    r_start =
        static_cast<std::size_t>(std::llround(static_cast<double>(begin) + *onset_r - onset_i));
    t_start =
        static_cast<std::size_t>(std::llround(static_cast<double>(begin) + *onset_t - onset_i));
  }
  if (analysis.alignment == Alignment::kFoot) {
    const std::optional<double> foot_i = DetectFoot(inc, begin, end, bi.noise, detect);
    const std::optional<double> foot_r = DetectFoot(inc, std::max(search_from(r_start), end),
                                                    r_start + length / 2, bi.noise, detect);
    const std::optional<double> foot_t =
        DetectFoot(tr, search_from(t_start), t_start + length / 2, bt.noise, detect);
    if (!foot_i || !foot_r || !foot_t) {
      ctx.Bad("analysis.alignment = \"foot\" but a pulse has no clear foot",
              "alignment = \"geometry\", or pulses that rise clearly above the noise",
              "analysis.alignment");
    }
    r_start =
        static_cast<std::size_t>(std::llround(static_cast<double>(begin) + *foot_r - *foot_i));
    t_start =
        static_cast<std::size_t>(std::llround(static_cast<double>(begin) + *foot_t - *foot_i));
  }
  if (config.windows.reflected_start) r_start = ctx.Index(*config.windows.reflected_start);
  if (config.windows.transmitted_start) t_start = ctx.Index(*config.windows.transmitted_start);
  r.reflected_shift = (static_cast<double>(r_start) - static_cast<double>(begin + n_r)) * dt;
  r.transmitted_shift = (static_cast<double>(t_start) - static_cast<double>(begin + n_t)) * dt;

  // The analysis window: the incident pulse plus a fifth for the specimen's response to end.
  // (never past the reflection's return to the incident gauge, which would enter the incident's
  // window).
  std::size_t window = std::min(length + length / 5, n_r);
  const std::size_t last = std::max(r_start, t_start);
  if (last + length > n) {
    const bool reflected = r_start >= t_start;
    ctx.Bad(
        fmt::format("the {} pulse is cut by the record end: its window runs to t = {:.2f} us, the "
                    "record to "
                    "{:.2f} us",
                    reflected ? "reflected" : "transmitted", ctx.Us(last + length), ctx.Us(n - 1)),
        "a record with more time after the trigger (or a shorter pulse)");
  }
  window = std::min(window, n - last);
  r.reflected_window = {
      record.Time(r_start), record.Time(r_start + length),
      onset_r ? std::optional<double>(record.Time(0) + *onset_r * dt) : std::nullopt};
  r.transmitted_window = {
      record.Time(t_start), record.Time(t_start + length),
      onset_t ? std::optional<double>(record.Time(0) + *onset_t * dt) : std::nullopt};

  double tr_peak = 0.0;
  for (std::size_t i = t_start; i < t_start + length; ++i)
    tr_peak = std::max(tr_peak, std::abs(tr[i]));
  if (!(tr_peak > detect.min_snr * bt.noise)) {
    ctx.Bad(fmt::format("no transmitted pulse between t = {:.2f} and {:.2f} us: its largest value "
                        "{:.3g} is {:.1f} "
                        "times the noise",
                        ctx.Us(t_start), ctx.Us(t_start + length), tr_peak,
                        bt.noise > 0 ? tr_peak / bt.noise : 0.0),
            "a transmitted pulse where the bar geometry puts it (check gauges.* and "
            "signals.transmitted_column)");
  }
  clipped = FindClippedGauges(ctx, begin, end, r_start, t_start, length);
  if (!clipped.empty()) return r;
  GaugeSpread(ctx, BarSide::kIncident, pre, begin, end, r);
  GaugeSpread(ctx, BarSide::kTransmitted, pre, t_start, t_start + length, r);
  if (onset_t) {
    r.notes.push_back(fmt::format(
        "transmitted pulse onset {:+.2f} us from its travel-time position",
        (*onset_t - static_cast<double>(begin + n_t) - (onset_i - static_cast<double>(begin))) *
            dt * 1e6));
  }

  // Gauges to faces.
  std::shared_ptr<const PhaseVelocityTable> table_i, table_t;
  if (analysis.dispersion_correction) {
    table_i = PhaseVelocityTable::Shared(bar_i.poisson_ratio);
    table_t = PhaseVelocityTable::Shared(bar_t.poisson_ratio);
  }
  const BarWave wave_i{c0, 0.5 * bar_i.diameter, table_i.get()};
  const BarWave wave_t{ct, 0.5 * bar_t.diameter, table_t.get()};
  // Context around each window: a quarter pulse, and on the side the waves are moved from, as
  // far as dispersion spreads a pulse over its path (the slowest phase velocity's lag).
  const std::size_t pad = length / 4;
  const auto spread = [&](double z, const BarWave& bar) {
    if (!bar.table) return pad;
    const double lag = z / bar.c0 * (1.0 / bar.table->min() - 1.0);
    return std::max(pad, std::min<std::size_t>(static_cast<std::size_t>(lag / dt), 2 * length));
  };
  const std::size_t gap_after_incident = r_start > begin + window ? r_start - (begin + window) : 0;
  const std::size_t gap_before_reflected = r_start > end ? r_start - end : 0;
  // The face grid of a wave moved back from its gauge: the travel time's whole samples, so that
  // its window's first sample lands on the face window's first, wherever the alignment put it.
  const auto grid = [&](std::size_t travel) {
    return static_cast<double>(n_i - static_cast<std::ptrdiff_t>(travel));
  };
  const std::vector<double> under = WithoutIncidentTail(ctx, inc, begin, r_start, bi.noise, r);
  const std::vector<double>& inc_r = under.empty() ? inc : under;
  const ModeShape shape = analysis.dispersion_correction && analysis.amplitude_correction
                              ? ModeShape::kGaugeToSection
                              : ModeShape::kNone;
  // The three face waves through bars `bi` and `bt` (each with or without its dispersion table).
  const auto face_waves = [&](const BarWave& bi_wave, const BarWave& bt_wave, ModeShape m) {
    return std::array<std::vector<double>, 3>{
        FaceWave(inc, begin, window, spread(li, bi_wave), std::min(pad, gap_after_incident), li,
                 static_cast<double>(n_i), dt, bi_wave, m),
        FaceWave(inc_r, r_start, window, std::min(pad, gap_before_reflected), spread(li, bi_wave),
                 -li, grid(n_r), dt, bi_wave, m),
        FaceWave(tr, t_start, window, pad, spread(lt, bt_wave), -lt, grid(n_t), dt, bt_wave, m)};
  };
  std::array<std::vector<double>, 3> waves = face_waves(wave_i, wave_t, shape);
  r.incident = std::move(waves[0]);
  r.reflected = std::move(waves[1]);
  r.transmitted = std::move(waves[2]);

  // 1D wave theory, each face on its own bar: F1 = (E A)_i (eps_i + eps_r), F2 = (E A)_t eps_t,
  // v1 = c_i (eps_i - eps_r), v2 = c_t eps_t. The 1-wave and 2-wave rates take F1 = F2 to
  // eliminate the transmitted or the reflected wave: with m = (E A)_t / (E A)_i,
  // 1-wave l e' = -2 c_i eps_r + (m c_i - c_t) eps_t, 2-wave l e' = 2 c_i eps_i - (m c_i + c_t)
  // eps_t
  // (-2 c0 eps_r and 2 c0 (eps_i - eps_t) for one bar material).
  const double ea_i = bar_i.AxialStiffness(), ea_t = bar_t.AxialStiffness();
  const double m = ea_t / ea_i;
  const double per_force = config.specimen.StressPerForce();
  const double l = config.specimen.GaugeLength();
  const double t_face0 = record.Time(begin) + static_cast<double>(n_i) * dt;
  r.time.resize(window);
  r.front_force.resize(window);
  r.back_force.resize(window);
  r.stress_1wave.resize(window);
  r.stress_2wave.resize(window);
  r.stress_3wave.resize(window);
  r.strain_rate_1wave.resize(window);
  r.strain_rate_2wave.resize(window);
  r.strain_rate_3wave.resize(window);
  for (std::size_t j = 0; j < window; ++j) {
    r.time[j] = t_face0 + static_cast<double>(j) * dt;
    r.front_force[j] = ea_i * (r.incident[j] + r.reflected[j]);
    r.back_force[j] = ea_t * r.transmitted[j];
    r.stress_1wave[j] = per_force * r.back_force[j];
    r.stress_2wave[j] = per_force * r.front_force[j];
    r.stress_3wave[j] = 0.5 * per_force * (r.front_force[j] + r.back_force[j]);
    r.strain_rate_1wave[j] = (-2.0 * c0 * r.reflected[j] + (m * c0 - ct) * r.transmitted[j]) / l;
    r.strain_rate_2wave[j] = (2.0 * c0 * r.incident[j] - (m * c0 + ct) * r.transmitted[j]) / l;
    r.strain_rate_3wave[j] = (c0 * (r.incident[j] - r.reflected[j]) - ct * r.transmitted[j]) / l;
  }
  r.stress = analysis.stress == WaveAnalysis::kOneWave   ? r.stress_1wave
             : analysis.stress == WaveAnalysis::kTwoWave ? r.stress_2wave
                                                         : r.stress_3wave;
  // What the dispersion corrections did to the peak: the same stress from waves moved at c0.
  if (wave_i.table) {
    const std::array<std::vector<double>, 3> plain =
        face_waves({c0, wave_i.radius, nullptr}, {ct, wave_t.radius, nullptr}, ModeShape::kNone);
    double top = 0.0, top_plain = 0.0;
    for (std::size_t j = 0; j < window; ++j) {
      const double f1 = ea_i * (plain[0][j] + plain[1][j]), f2 = ea_t * plain[2][j];
      const double s_plain =
          per_force * (analysis.stress == WaveAnalysis::kOneWave   ? f2
                       : analysis.stress == WaveAnalysis::kTwoWave ? f1
                                                                   : 0.5 * (f1 + f2));
      top = std::max(top, r.stress[j]);
      top_plain = std::max(top_plain, s_plain);
    }
    r.dispersion_peak_change = top_plain > 0 ? top / top_plain - 1.0 : 0.0;
  }
  r.strain_rate = analysis.strain_rate == WaveAnalysis::kOneWave   ? r.strain_rate_1wave
                  : analysis.strain_rate == WaveAnalysis::kTwoWave ? r.strain_rate_2wave
                                                                   : r.strain_rate_3wave;
  r.strain.assign(window, 0.0);
  for (std::size_t j = 1; j < window; ++j) {
    r.strain[j] = r.strain[j - 1] + 0.5 * dt * (r.strain_rate[j - 1] + r.strain_rate[j]);
  }

  // Peak: the top of a least-squares quartic through the samples around the largest one,
  // so gauge noise neither lifts the peak nor moves its time as the bare maximum would.
  const auto [ip, half_width] = PeakWindow(r.stress);
  const PeakEstimate peak = RefinePeak(r.stress, ip, half_width);
  const auto at = [&](const std::vector<double>& v) {
    const auto j = std::min(static_cast<std::size_t>(peak.index), window - 2);
    const double f = peak.index - static_cast<double>(j);
    return (1.0 - f) * v[j] + f * v[j + 1];
  };
  r.peak_stress = peak.value;
  r.time_of_peak = t_face0 + peak.index * dt;
  r.strain_at_peak = at(r.strain);
  r.strain_rate_at_peak = at(r.strain_rate);
  r.equilibrium_ratio_at_peak =
      r.back_force[ip] != 0.0 ? r.front_force[ip] / r.back_force[ip] : 0.0;
  const auto [best_a, best_b] = LongestPlateau(r.strain_rate, ip, analysis.plateau_fraction);
  if (best_b > best_a) {
    double sum = 0.0, lo = r.strain_rate[best_a], hi = lo, ratio_sum = 0.0;
    std::size_t ratio_count = 0;
    const double f2_max = *std::max_element(r.back_force.begin(), r.back_force.end());
    for (std::size_t j = best_a; j < best_b; ++j) {
      sum += r.strain_rate[j];
      lo = std::min(lo, r.strain_rate[j]);
      hi = std::max(hi, r.strain_rate[j]);
      if (r.back_force[j] > 0.05 * f2_max) {
        ratio_sum += r.front_force[j] / r.back_force[j];
        ++ratio_count;
      }
    }
    r.plateau = {sum / static_cast<double>(best_b - best_a), lo, hi, r.time[best_a],
                 r.time[best_b - 1]};
    r.equilibrium_ratio_plateau =
        ratio_count > 0 ? ratio_sum / static_cast<double>(ratio_count) : 0.0;
  } else {
    r.notes.push_back("the strain rate never rises above zero before the peak: no plateau");
  }

  LoadingBranch(analysis, ip, r);
  WaveEnergies(config, dt, peak.index, r);

  if (config.crack) {
    const double t = config.crack->time;
    if (t < r.time.front() || t > r.time.back()) {
      throw core::InputError(
          core::Error{core::Location{record.source, 0, 0, "crack.time"},
                      fmt::format("crack.time = {:.6g} s is outside the analysed window [{:.6g}, "
                                  "{:.6g}] s (specimen clock)",
                                  t, r.time.front(), r.time.back()),
                      "a crack time while the specimen is loaded"});
    }
    const double u = (t - r.time.front()) / dt;
    const auto j = std::min(static_cast<std::size_t>(u), window - 2);
    const double f = u - static_cast<double>(j);
    r.crack_time = t;
    r.crack_damage_stress = (1.0 - f) * r.stress[j] + f * r.stress[j + 1];
    r.crack_damage_ratio = *r.crack_damage_stress / r.peak_stress;
  }
  return r;
}

}  // namespace

ReduceResult Reduce(const ShpbConfig& config, const BarRecord& record) {
  std::optional<BarRecord> edited;  // the record with its clipped gauges left out
  std::vector<std::string> dropped;
  while (true) {
    std::vector<ClipFinding> clipped;
    ReduceResult r = ReduceOnce(config, edited ? *edited : record, clipped);
    if (clipped.empty()) {
      r.warnings.insert(r.warnings.begin(), dropped.begin(), dropped.end());
      return r;
    }
    if (!edited) edited = record;
    for (const ClipFinding& f : clipped) {
      GaugeSignal& g = edited->gauges[f.gauge];
      if (edited->Averaged(g.bar) < 2) {
        throw core::InputError(
            core::Error{core::Location{record.source, 0, 0, f.key}, f.what, f.expected});
      }
      g.dropped = f.what;
      dropped.push_back(fmt::format("{}: the gauge is left out of the {} bar's average ({} remain)",
                                    f.what, core::EnumToString(g.bar), edited->Averaged(g.bar)));
    }
    edited->Average();
  }
}

}  // namespace rocklab::shpb
