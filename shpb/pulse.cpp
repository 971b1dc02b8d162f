#include "shpb/pulse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rocklab::shpb {

Baseline MeasureBaseline(std::span<const double> signal, std::size_t count) {
  Baseline b;
  count = std::min(count, signal.size());
  if (count == 0) return b;
  // Samples beyond 5 robust standard deviations (1.4826 x the median absolute deviation) of the
  // median are spikes, not noise; without any spread (a noise-free or coarsely quantised record)
  // every sample counts.
  std::vector<double> v(signal.begin(), signal.begin() + static_cast<std::ptrdiff_t>(count));
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(count / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double median = *mid;
  for (double& x : v) x = std::abs(x - median);
  std::nth_element(v.begin(), mid, v.end());
  const double reach = 5.0 * 1.4826 * *mid;
  const auto kept = [&](double x) { return !(reach > 0) || std::abs(x - median) <= reach; };
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!kept(signal[i])) continue;
    sum += signal[i];
    ++b.samples;
  }
  b.level = sum / static_cast<double>(b.samples);
  double ss = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (kept(signal[i])) ss += (signal[i] - b.level) * (signal[i] - b.level);
  }
  b.noise = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(b.samples - 1, 1)));
  return b;
}

namespace {

// Onset by extrapolating the edge through the threshold crossing c and the half-height point.
double ExtrapolatedOnset(std::span<const double> s, std::size_t c, std::size_t to, double height) {
  std::size_t h = c;
  while (h + 1 < to && s[h] < 0.5 * height) ++h;
  const double rise = s[h] - s[c];
  if (h == c || rise <= 0) return static_cast<double>(c);
  const double onset = static_cast<double>(c) - s[c] * static_cast<double>(h - c) / rise;
  return std::max(onset, 0.0);
}

}  // namespace

std::optional<Pulse> DetectPulse(std::span<const double> s, std::size_t from, std::size_t to,
                                 double noise, const DetectOptions& options, std::string& reason) {
  to = std::min(to, s.size());
  if (from >= to) {
    reason = "the search range is empty";
    return std::nullopt;
  }
  // The largest value the signal holds for three samples: a spike of one or two is not the pulse.
  std::size_t ip = from;
  double peak = s[from];
  for (std::size_t i = from; i + 2 < to; ++i) {
    const double held = std::min({s[i], s[i + 1], s[i + 2]});
    if (held > peak) peak = held, ip = i;
  }
  if (!(peak > options.min_snr * noise) || peak <= 0) {
    reason = fmt::format(
        "the largest compressive value {:.3g} is {:.1f} times the noise level {:.3g}, "
        "below the {:g} needed",
        peak, noise > 0 ? peak / noise : 0.0, noise, options.min_snr);
    return std::nullopt;
  }
  const double threshold =
      std::max(options.threshold_fraction * peak, options.noise_factor * noise);
  const double floor = std::max(2.0 * noise, 0.02 * peak);
  // The excursions above the threshold (each ends once the signal has stayed below it for a
  // while); the pulse is the first of at least a quarter of the longest one's length, so that a
  // noise burst or a spike before the foot is not taken for it, nor a later, larger pulse.
  std::vector<std::pair<std::size_t, std::size_t>> excursions;  // first and last sample above
  std::size_t longest = 0;
  for (std::size_t i = from; i < to;) {
    while (i < to && s[i] < threshold) ++i;
    if (i >= to) break;
    std::size_t last = i, below = 0;
    for (std::size_t k = i + 1; k < to; ++k) {
      if (s[k] >= threshold) {
        last = k;
        below = 0;
      } else if (++below > std::max<std::size_t>(8, (last - i) / 20)) {
        break;
      }
    }
    excursions.emplace_back(i, last);
    longest = std::max(longest, last - i + 1);
    i = last + 1;
  }
  std::size_t c = ip;
  for (const auto& [first, last] : excursions) {
    if (4 * (last - first + 1) >= longest) {
      c = first;
      break;
    }
  }
  Pulse p;
  p.begin = c;
  while (p.begin > from && s[p.begin - 1] > floor) --p.begin;
  // The pulse's largest value, then its end: the first point after which the signal stays
  // below the threshold for a while, extended while it is above the noise band.
  std::size_t e = c;
  std::size_t below = 0;
  std::size_t last_above = c;
  double largest = s[c];
  for (; e < to; ++e) {
    if (s[e] >= threshold) {
      last_above = e;
      below = 0;
      largest = std::max(largest, s[e]);
    } else if (++below > std::max<std::size_t>(8, (e - c) / 20)) {
      break;
    }
  }
  p.end = last_above + 1;
  while (p.end < to && s[p.end] > floor) ++p.end;
  p.peak = largest;
  p.onset = ExtrapolatedOnset(s, c, to, largest);
  return p;
}

namespace {

// The first crossing of |s| above the threshold in [from, to) that holds for a few samples (a lone
// noise spike is not one), with the largest |s| there; nullopt when there is none.
std::optional<std::pair<std::size_t, double>> FirstHeldCrossing(std::span<const double> s,
                                                                std::size_t from, std::size_t to,
                                                                double noise,
                                                                const DetectOptions& options) {
  to = std::min(to, s.size());
  if (from >= to) return std::nullopt;
  double largest = 0.0;
  for (std::size_t i = from; i < to; ++i) largest = std::max(largest, std::abs(s[i]));
  if (!(largest > options.min_snr * noise)) return std::nullopt;
  const double threshold =
      std::max(options.threshold_fraction * largest, options.noise_factor * noise);
  const std::size_t hold = std::max<std::size_t>(3, (to - from) / 100);
  std::size_t run = 0;
  for (std::size_t i = from; i < to; ++i) {
    run = std::abs(s[i]) >= threshold ? run + 1 : 0;
    if (run == hold) return std::pair{i + 1 - hold, largest};
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> DetectOnset(std::span<const double> s, std::size_t from, std::size_t to,
                                  double noise, const DetectOptions& options) {
  to = std::min(to, s.size());
  const auto crossing = FirstHeldCrossing(s, from, to, noise, options);
  if (!crossing) return std::nullopt;
  const auto [c, largest] = *crossing;
  const double sign = s[c] < 0 ? -1.0 : 1.0;
  std::vector<double> local(s.begin() + static_cast<std::ptrdiff_t>(from),
                            s.begin() + static_cast<std::ptrdiff_t>(to));
  for (auto& v : local) v *= sign;
  return static_cast<double>(from) + ExtrapolatedOnset(local, c - from, local.size(), largest);
}

std::optional<double> DetectFoot(std::span<const double> s, std::size_t from, std::size_t to,
                                 double noise, const DetectOptions& options) {
  const auto crossing = FirstHeldCrossing(s, from, to, noise, options);
  if (!crossing) return std::nullopt;
  const auto [c, largest] = *crossing;
  const double level = std::max(3.0 * noise, 0.02 * largest);
  std::size_t i = c;
  while (i > from && std::abs(s[i - 1]) > level) --i;
  if (i == from) return static_cast<double>(from);
  // The crossing of the level between samples i - 1 (at or below it) and i (above it).
  const double a = std::abs(s[i - 1]), b = std::abs(s[i]);
  return static_cast<double>(i - 1) + (b > a ? (level - a) / (b - a) : 1.0);
}

std::size_t LongestRunAt(std::span<const double> raw, std::size_t from, std::size_t to,
                         double level) {
  std::size_t best = 0;
  std::size_t run = 0;
  to = std::min(to, raw.size());
  for (std::size_t i = from; i < to; ++i) {
    run = raw[i] == level ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

}  // namespace rocklab::shpb
