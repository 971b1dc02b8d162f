#include "shpb/pulse.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace rocklab::shpb {

Baseline MeasureBaseline(std::span<const double> signal, std::size_t count) {
  Baseline b;
  count = std::min(count, signal.size());
  b.samples = count;
  if (count == 0) return b;
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += signal[i];
  b.level = sum / static_cast<double>(count);
  double ss = 0.0;
  for (std::size_t i = 0; i < count; ++i) ss += (signal[i] - b.level) * (signal[i] - b.level);
  b.noise = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(count - 1, 1)));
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
  const auto peak_it = std::max_element(s.begin() + static_cast<std::ptrdiff_t>(from),
                                        s.begin() + static_cast<std::ptrdiff_t>(to));
  const double peak = *peak_it;
  if (!(peak > options.min_snr * noise) || peak <= 0) {
    reason = fmt::format("the largest compressive value {:.3g} is {:.1f} times the noise level {:.3g}, "
                         "below the {:g} needed",
                         peak, noise > 0 ? peak / noise : 0.0, noise, options.min_snr);
    return std::nullopt;
  }
  const double threshold = std::max(options.threshold_fraction * peak, options.noise_factor * noise);
  const double floor = std::max(2.0 * noise, 0.02 * peak);
  std::size_t c = from;
  while (c < to && s[c] < threshold) ++c;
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

std::optional<double> DetectOnset(std::span<const double> s, std::size_t from, std::size_t to,
                                  double noise, const DetectOptions& options) {
  to = std::min(to, s.size());
  if (from >= to) return std::nullopt;
  double largest = 0.0;
  for (std::size_t i = from; i < to; ++i) largest = std::max(largest, std::abs(s[i]));
  if (!(largest > options.min_snr * noise)) return std::nullopt;
  const double threshold = std::max(options.threshold_fraction * largest, options.noise_factor * noise);
  // The first crossing that holds for a few samples: a lone noise spike is not an onset.
  const std::size_t hold = std::max<std::size_t>(3, (to - from) / 100);
  std::size_t c = from;
  std::size_t run = 0;
  for (std::size_t i = from; i < to; ++i) {
    run = std::abs(s[i]) >= threshold ? run + 1 : 0;
    if (run == hold) {
      c = i + 1 - hold;
      break;
    }
  }
  if (run < hold) return std::nullopt;
  const double sign = s[c] < 0 ? -1.0 : 1.0;
  std::vector<double> local(s.begin() + static_cast<std::ptrdiff_t>(from), s.begin() + static_cast<std::ptrdiff_t>(to));
  for (auto& v : local) v *= sign;
  return static_cast<double>(from) + ExtrapolatedOnset(local, c - from, local.size(), largest);
}

std::size_t LongestRunAt(std::span<const double> raw, std::size_t from, std::size_t to, double level) {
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
