// Baseline removal and pulse detection on bar gauge signals.
//
// The baseline is the mean of the pre-trigger part (the samples before the incident pulse's
// foot, or a set duration), and its standard deviation is the noise level, both without the
// samples beyond 5 robust standard deviations of its median (a trigger spike). The incident pulse
// is the first compressive excursion above max(threshold x peak, 5 x noise) (the peak: the largest
// value held for three samples, so that a spike is not taken for it) that lasts at least a
// quarter of the longest excursion (a noise burst or a spike before the foot is an excursion of
// its own, and a short one): its start is where the signal, walking back from that crossing, falls
// to the noise band; its end where it falls back after staying below the threshold; its onset is
// the straight-line extrapolation of the rising edge (threshold to half height) to zero, a start
// time that noise does not move.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rocklab::shpb {

struct Baseline {
  double level = 0.0;       // mean of the pre-trigger samples
  double noise = 0.0;       // their standard deviation
  std::size_t samples = 0;  // kept (spikes left out)
};

Baseline MeasureBaseline(std::span<const double> signal, std::size_t count);

struct Pulse {
  std::size_t begin = 0;  // first sample of the pulse
  std::size_t end = 0;    // one past its last sample
  double onset = 0.0;     // fractional sample index of the extrapolated onset
  double peak = 0.0;      // largest value in the pulse
  std::size_t length() const { return end - begin; }
};

struct DetectOptions {
  double threshold_fraction = 0.1;  // of the largest value
  double noise_factor = 5.0;        // threshold at least this many noise levels
  double min_snr = 10.0;            // a pulse needs a peak of at least this many noise levels
};

// The first pulse of positive sign in signal[from, to) (signal already baseline-free).
// nullopt when nothing rises above the threshold; `reason` then says why.
std::optional<Pulse> DetectPulse(std::span<const double> signal, std::size_t from, std::size_t to,
                                 double noise, const DetectOptions& options, std::string& reason);

// The extrapolated onset (fractional index) of the first crossing of |signal| above the
// threshold in [from, to); nullopt when there is none.
std::optional<double> DetectOnset(std::span<const double> signal, std::size_t from, std::size_t to,
                                  double noise, const DetectOptions& options);

// The foot (fractional index) of that first crossing: where |signal|, walking back from it, falls
// to max(3 x noise, 2 % of the largest value), interpolated between samples; nullopt as above.
std::optional<double> DetectFoot(std::span<const double> signal, std::size_t from, std::size_t to,
                                 double noise, const DetectOptions& options);

// The longest run of consecutive samples in raw[from, to) sitting exactly at `level`.
std::size_t LongestRunAt(std::span<const double> raw, std::size_t from, std::size_t to,
                         double level);

}  // namespace rocklab::shpb
