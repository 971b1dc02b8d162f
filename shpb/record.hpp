// A bar record: the two gauge channels on one uniform time base, read from a CSV export or a
// LANL self-describing .raw file, converted to strain with compression positive.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "shpb/config.hpp"

namespace rocklab::shpb {

struct BarRecord {
  std::string source;               // file name, for messages
  double t0 = 0.0;                  // s, time of sample 0 on the recorder clock
  double dt = 0.0;                  // s, sample interval
  std::vector<double> incident;     // strain, compression positive
  std::vector<double> transmitted;  // strain, compression positive
  std::vector<double> incident_raw;     // file units, for the clipping check and plots
  std::vector<double> transmitted_raw;
  std::string raw_unit;             // "strain" or "V"
  std::size_t size() const { return incident.size(); }
  double Time(std::size_t i) const { return t0 + dt * static_cast<double>(i); }
};

// Reads the signals the config names (CSV, or .raw by extension) and converts them to strain.
// A time column that is not uniformly sampled, too short a record, or a bad cell is an
// InputError naming the file, row and column.
BarRecord LoadRecord(const ShpbConfig& config);

// A LANL HopPyBar-style .raw file: tab-separated cp1252 text, property/value pairs in columns
// 1-2, the incident/reflected and transmitted waveforms (t0, dt, then volts) in columns 3-4.
struct LanlRaw {
  std::map<std::string, std::string> properties;  // names as written, e.g. "Incident Bar Gain"
  double t0 = 0.0;                 // s
  double dt = 0.0;                 // s
  std::vector<double> incident;    // V
  std::vector<double> transmitted; // V
};

LanlRaw ReadLanlRaw(const std::filesystem::path& path);

// A reduce config from a .raw file's own metadata: bars, gauges, specimen, half-bridge gauge
// chain (strain = V (2/GF) / (gain x excitation)). `notes` receives every interpretation made
// (the density written in g/cm^3 under a kg/m^3 label, which gain field was used).
ShpbConfig ConfigFromLanlRaw(const std::filesystem::path& path, std::vector<std::string>& notes);

}  // namespace rocklab::shpb
