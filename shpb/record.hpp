// A bar record: the gauge channels on one uniform time base, read from a CSV export or a LANL
// self-describing .raw file, converted to strain with compression positive. A bar's signal is
// the mean of its gauges in use (one a bar unless [[signals.gauge]] names more).
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "shpb/config.hpp"

namespace rocklab::shpb {

struct GaugeSignal {
  std::string column;  // its column in the file (the bar's name for a .raw file)
  BarSide bar = BarSide::kIncident;
  bool use = true;      // the config's: averaged into its bar's signal
  std::string dropped;  // why the reduction left a gauge in use out (clipped); empty: kept
  std::optional<double> clip_level;  // recorder limit in file units
  std::optional<double> range_low,
      range_high;              // the recorder's range from a scope file's header, file units
  bool named = false;          // one of [[signals.gauge]] (messages name it)
  std::vector<double> raw;     // file units, for the clipping check
  std::vector<double> strain;  // compression positive
  bool Averaged() const { return use && dropped.empty(); }
};

struct BarRecord {
  std::string source;               // file name, for messages
  double t0 = 0.0;                  // s, time of sample 0 on the recorder clock
  double dt = 0.0;                  // s, sample interval
  std::vector<double> incident;     // strain, compression positive: the mean of the bar's gauges
  std::vector<double> transmitted;  // strain, compression positive
  std::vector<GaugeSignal> gauges;
  std::string raw_unit;  // "strain" or "V"
  std::size_t size() const { return incident.size(); }
  // Sample i's time t0 + dt i with the product rounded on its own (fma(a, b, 0) is a b rounded
  // once), and a fractional sample x's (an onset) in one rounding: each the same bits whether or
  // not a compiler would fuse the expression.
  double Time(std::size_t i) const { return t0 + std::fma(dt, static_cast<double>(i), 0.0); }
  double TimeAt(double x) const { return std::fma(dt, x, t0); }
  // incident and transmitted as the means of each bar's averaged gauges.
  void Average();
  // The gauges of `bar` that are averaged.
  std::size_t Averaged(BarSide bar) const;
};

// A record of strains already (a virtual bar's, a test's): one gauge a bar, its raw values the
// strains, on the time base t0 + i dt.
BarRecord StrainRecord(std::string source, double t0, double dt, std::vector<double> incident,
                       std::vector<double> transmitted);

// The same from a caller's samples (time in s, strains compression positive): InputError naming
// `source` and the sample (its index as the line) when the lengths differ, a time is off a
// uniform grid by half a step, or a strain is not finite.
BarRecord StrainRecordOf(std::string source, const std::vector<double>& time,
                         std::vector<double> incident, std::vector<double> transmitted);

// Reads the signals the config names (CSV, or .raw by extension) and converts them to strain.
// A time column that is not uniformly sampled, too short a record, or a bad cell is an
// InputError naming the file, row and column.
BarRecord LoadRecord(const ShpbConfig& config);

// A LANL HopPyBar-style .raw file: tab-separated cp1252 text, property/value pairs in columns
// 1-2, the incident/reflected and transmitted waveforms (t0, dt, then volts) in columns 3-4.
struct LanlRaw {
  std::map<std::string, std::string> properties;  // names as written, e.g. "Incident Bar Gain"
  double t0 = 0.0;                                // s
  double dt = 0.0;                                // s
  std::vector<double> incident;                   // V
  std::vector<double> transmitted;                // V
};

LanlRaw ReadLanlRaw(const std::filesystem::path& path);

// A reduce config from a .raw file's own metadata: bars, gauges, specimen, half-bridge gauge
// chain (strain = V (2/GF) / (gain x excitation)). `notes` receives every interpretation made
// (the density written in g/cm^3 under a kg/m^3 label, which gain field was used).
ShpbConfig ConfigFromLanlRaw(const std::filesystem::path& path, std::vector<std::string>& notes);

}  // namespace rocklab::shpb
