// The parts of shpb::Reduce (shpb/reduce.cpp) that live in files of their own: the record's
// checks (shpb/gauge_checks.cpp: clipping, gauge spread, polarity and column order) and the
// readings of the specimen histories (shpb/readings.cpp: loading branch, wave energies).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "shpb/pulse.hpp"
#include "shpb/reduce.hpp"

namespace rocklab::shpb::detail {

// The record being reduced and its config, with the messages' shared parts.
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

// A clipped pulse on one gauge: what the message says, and the key to look at.
struct ClipFinding {
  std::size_t gauge = 0;
  std::string what, expected, key;
};

// Every averaged gauge's pulse windows checked for clipping; the first finding of each gauge.
std::vector<ClipFinding> FindClippedGauges(const Context& c, std::size_t begin, std::size_t end,
                                           std::size_t r_start, std::size_t t_start,
                                           std::size_t length);

// Several gauges on a bar: the spread of their pulses in [from, to) against their average, warned
// above the tolerance naming the farthest gauge.
void GaugeSpread(const Context& c, BarSide bar, std::size_t pre, std::size_t from, std::size_t to,
                 ReduceResult& r);

// A tensile first incident pulse (reversed polarity) or a transmitted channel that moves first
// (swapped columns) is an InputError naming the key.
void CheckPolarityAndOrder(const Context& c, const Baseline& incident, std::size_t baseline_count);

// The loading branch (half the peak stress up to the peak at sample ip): its mean strain rate
// and equilibrium ratio, warned when out of equilibrium.
void LoadingBranch(const AnalysisOptions& analysis, std::size_t ip, ReduceResult& r);

// The face waves' energies over the window and up to the (fractional) peak sample.
void WaveEnergies(const ShpbConfig& config, double dt, double peak, ReduceResult& r);

// The specimen's forces, stresses, strain rates (1-, 2- and 3-wave) and strain from the face waves
// r.incident, r.reflected and r.transmitted, on the face clock from t_face0.
void SpecimenHistories(const ShpbConfig& config, double t_face0, double dt, ReduceResult& r);

// What the dispersion corrections did to the peak stress: against the stress of the face waves
// moved at c0 (`plain`).
double DispersionPeakChange(const ShpbConfig& config,
                            const std::array<std::vector<double>, 3>& plain,
                            const std::vector<double>& stress);

}  // namespace rocklab::shpb::detail
