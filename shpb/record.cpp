#include "shpb/record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "shpb/bridge.hpp"
#include "shpb/scope.hpp"

namespace rocklab::shpb {

namespace {

constexpr std::size_t kMinSamples = 64;

[[noreturn]] void Bad(const std::string& file, int line, std::string what, std::string expected) {
  throw core::InputError(
      core::Error{core::Location{file, line, 0, {}}, std::move(what), std::move(expected)});
}

// Uniform sampling check: every time within half a sample of t0 + i dt.
void CheckUniform(const std::vector<double>& time, const core::CsvTable& table,
                  const std::string& column) {
  const std::size_t n = time.size();
  const double dt = (time.back() - time.front()) / static_cast<double>(n - 1);
  if (!(dt > 0)) {
    Bad(table.source(), table.LineOfRow(0), fmt::format("column '{}' does not increase", column),
        "times in increasing order");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double expected = time.front() + dt * static_cast<double>(i);
    if (std::abs(time[i] - expected) > 0.5 * dt) {
      Bad(table.source(), table.LineOfRow(i),
          fmt::format("column '{}': time {:.9g} s is {:.3g} samples off a uniform {:.6g} s grid",
                      column, time[i], (time[i] - expected) / dt, dt),
          "uniformly sampled times (a gap or a repeated row?)");
    }
  }
}

double Parse(const std::string& text, bool& ok) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  while (first < last && *first == ' ') ++first;
  if (first < last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, v);
  ok = ec == std::errc() && ptr == last && std::isfinite(v);
  return v;
}

std::vector<std::string> SplitTabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find('\t', start);
    out.push_back(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  for (auto& cell : out) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
  }
  return out;
}

// No bar stays elastic past kMaxBarStress (maraging steel yields near 2.5 GPa) or kMaxBarStrain
// (polymer bars): a record whose swing passes them is in the wrong unit, factor or gain.
constexpr double kMaxBarStress = 5e9;   // Pa
constexpr double kMaxBarStrain = 0.05;  // -

void CheckElastic(const std::vector<double>& strain, const char* channel, const ShpbConfig& config,
                  BarSide bar, const std::string& file) {
  // The record's swing (at most twice the largest departure from its baseline).
  const auto [lo, hi] = std::minmax_element(strain.begin(), strain.end());
  const double largest = strain.empty() ? 0.0 : *hi - *lo;
  const double modulus = config.bars.Of(bar).youngs_modulus;
  const double stress = largest * modulus;
  if (largest <= kMaxBarStrain && stress <= kMaxBarStress) return;
  const SignalOptions& s = config.signals;
  const std::string cause = s.Volts() ? "signals.units (millivolts read as volts?), gauge_factor, "
                                        "excitation_voltage or amplifier_gain"
                            : s.units == SignalUnit::kStrain
                                ? "signals.units (a record in microstrain read as strain?)"
                                : "signals.units";
  throw core::InputError(
      core::Error{core::Location{file, 0, 0, "signals.units"},
                  fmt::format("the {} gauge swings through a bar strain of {:.3g} ({:.3g} Pa at "
                              "the bar's Young's modulus {:.3g} Pa), which no elastic bar carries",
                              channel, largest, stress, modulus),
                  fmt::format("bar strains below {} and {:.0e} Pa: check {}", kMaxBarStrain,
                              kMaxBarStress, cause)});
}

}  // namespace

LanlRaw ReadLanlRaw(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(core::ReadInputFile(path, "LANL .raw file"));
  LanlRaw raw;
  std::string line;
  int line_no = 0;
  core::ErrorList errors;
  std::vector<double>* columns[2] = {&raw.incident, &raw.transmitted};
  double header[2][2] = {{0, 0}, {0, 0}};
  while (std::getline(in, line)) {
    ++line_no;
    const auto cells = SplitTabs(line);
    if (!cells.empty() && !cells[0].empty() && cells.size() >= 2)
      raw.properties[cells[0]] = cells[1];
    if (line_no == 1) {
      if (cells.size() < 4 || cells[2].find("Waveform") == std::string::npos) {
        Bad(file, 1, "not a LANL .raw file",
            "a tab-separated header with waveform columns 3 and 4");
      }
      continue;
    }
    for (int c = 0; c < 2; ++c) {
      const std::size_t col = 2 + static_cast<std::size_t>(c);
      if (col >= cells.size() || cells[col].empty()) continue;
      bool ok = false;
      const double v = Parse(cells[col], ok);
      if (!ok) {
        errors.Add(core::Location{file, line_no, static_cast<int>(col + 1), {}},
                   fmt::format("'{}'", cells[col]), "a finite number");
        continue;
      }
      if (line_no <= 3) {
        header[c][line_no - 2] = v;
      } else {
        columns[c]->push_back(v);
      }
    }
  }
  errors.ThrowIfAny();
  if (line_no == 0)
    Bad(file, 0, "the .raw file is empty", "a LANL .raw header and two waveform columns");
  if (line_no < 3)
    Bad(file, line_no, "the .raw file ends inside its header",
        "rows 2 and 3 with t0 and dt, then samples");
  if (raw.incident.empty() || raw.transmitted.empty()) {
    Bad(file, line_no, "the .raw file holds no samples", "waveform samples from row 4 on");
  }
  if (raw.incident.size() != raw.transmitted.size()) {
    Bad(file, 0,
        fmt::format("waveform columns differ in length ({} and {} samples)", raw.incident.size(),
                    raw.transmitted.size()),
        "two waveforms of equal length");
  }
  if (header[0][1] <= 0 || header[0][0] != header[1][0] || header[0][1] != header[1][1]) {
    Bad(file, 3, "the two waveforms do not share one time base", "equal t0 and dt in rows 2 and 3");
  }
  raw.t0 = header[0][0];
  raw.dt = header[0][1];
  return raw;
}

ShpbConfig ConfigFromLanlRaw(const std::filesystem::path& path, std::vector<std::string>& notes) {
  const LanlRaw raw = ReadLanlRaw(path);
  const std::string file = path.string();
  core::ErrorList errors;
  auto number = [&](const std::string& key) {
    auto it = raw.properties.find(key);
    if (it == raw.properties.end()) {
      errors.Add(core::Location{file, 0, 0, key}, fmt::format("missing property '{}'", key),
                 "the LANL header field");
      return 0.0;
    }
    bool ok = false;
    const double v = Parse(it->second, ok);
    if (!ok || v <= 0) {
      errors.Add(core::Location{file, 0, 0, key},
                 fmt::format("property '{}' = '{}'", key, it->second), "a positive number");
    }
    return v;
  };
  const auto bar = [&](const std::string& name) {
    BarOptions b;
    b.youngs_modulus = number(name + " Bar Young's Modulus(GPa)") * 1e9;
    b.poisson_ratio = number(name + " Bar Poisson Ratio");
    b.diameter = number(name + " Bar Diameter(mm)") * 1e-3;
    b.wave_speed = number(name + " Bar Rod Sound Speed(m/s)");
    b.density = number(name + " Bar Density(kg/m^3)");
    if (b.density > 0 && b.density < 100) {
      notes.push_back(
          fmt::format("{}: {} bar density {} under a kg/m^3 label read as g/cm^3 ({} kg/m^3)", file,
                      name, b.density, b.density * 1000));
      b.density *= 1000;
    }
    return b;
  };
  ShpbConfig c;
  c.bars = bar("Incident");
  const BarOptions t = bar("Transmitted");
  const auto differs = [](double a, double b) {
    return a != b ? std::optional<double>(b) : std::nullopt;
  };
  BarOverride o{differs(c.bars.youngs_modulus, t.youngs_modulus),
                differs(c.bars.density, t.density), differs(c.bars.diameter, t.diameter),
                differs(c.bars.poisson_ratio, t.poisson_ratio),
                differs(*c.bars.wave_speed, *t.wave_speed)};
  if (o.youngs_modulus || o.density || o.diameter || o.poisson_ratio || o.wave_speed) {
    o.wave_speed = t.wave_speed;  // the header's measured speed, not sqrt(E / rho)
    c.bars.transmitted = o;
  }
  c.gauges.incident_distance = number("Incident Bar Strain Gage Location(mm)") * 1e-3;
  c.gauges.transmitted_distance = number("Transmitted Bar Strain Gage Location(mm)") * 1e-3;
  c.specimen.kind = SpecimenKind::kCylinder;
  c.specimen.diameter = number("Initial Sample Diameter(mm)") * 1e-3;
  c.specimen.length = number("Initial Sample Length(mm)") * 1e-3;
  c.signals.file = path;
  c.signals.units = SignalUnit::kVolt;
  c.signals.bridge = Bridge::kHalf;
  c.signals.gauge_factor = number("Incident Bar Calibrated Gage Factor");
  c.signals.excitation_voltage = number("Incident Bar Excitation Voltage(V)");
  c.signals.amplifier_gain = number("Incident/Reflected Bar Gain");
  c.signals.transmitted_gauge_factor = number("Transmitted Bar Calibrated Gage Factor");
  c.signals.transmitted_excitation_voltage = number("Transmitted Bar Excitation Voltage(V)");
  c.signals.transmitted_amplifier_gain = number("Transmitted Bar Gain");
  c.signals.compression_positive = true;
  errors.ThrowIfAny();
  notes.push_back(fmt::format(
      "{}: gains from 'Incident/Reflected Bar Gain' ({}) and 'Transmitted Bar Gain' ({}), "
      "half bridge: strain = V (2/GF) / (gain x excitation)",
      file, c.signals.amplifier_gain, *c.signals.transmitted_amplifier_gain));
  const auto loading = raw.properties.find("Test Loading");
  if (loading != raw.properties.end() && loading->second != "Compression") {
    throw core::InputError(core::Error{core::Location{file, 0, 0, "Test Loading"},
                                       fmt::format("test loading '{}'", loading->second),
                                       "a compression test (tension bars are not supported)"});
  }
  return c;
}

BarRecord StrainRecord(std::string source, double t0, double dt, std::vector<double> incident,
                       std::vector<double> transmitted) {
  BarRecord r;
  r.source = std::move(source);
  r.t0 = t0;
  r.dt = dt;
  r.raw_unit = "strain";
  for (auto [bar, name, values] :
       {std::tuple{BarSide::kIncident, "incident", &incident},
        std::tuple{BarSide::kTransmitted, "transmitted", &transmitted}}) {
    GaugeSignal g;
    g.column = name;
    g.bar = bar;
    g.raw = *values;
    g.strain = std::move(*values);
    r.gauges.push_back(std::move(g));
  }
  r.Average();
  return r;
}

void BarRecord::Average() {
  for (const BarSide bar : {BarSide::kIncident, BarSide::kTransmitted}) {
    std::vector<double>& mean = bar == BarSide::kIncident ? incident : transmitted;
    const std::size_t count = Averaged(bar);
    mean.assign(gauges.empty() ? 0 : gauges.front().strain.size(), 0.0);
    for (const GaugeSignal& g : gauges) {
      if (g.bar != bar || !g.Averaged()) continue;
      for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += g.strain[i];
    }
    if (count > 1) {
      for (double& v : mean) v /= static_cast<double>(count);
    }
  }
}

std::size_t BarRecord::Averaged(BarSide bar) const {
  return static_cast<std::size_t>(
      std::count_if(gauges.begin(), gauges.end(),
                    [&](const GaugeSignal& g) { return g.bar == bar && g.Averaged(); }));
}

namespace {

// The gauges the config names: [[signals.gauge]], or one a bar from the two column keys.
std::vector<GaugeChannelOptions> Channels(const SignalOptions& s) {
  if (!s.gauge.empty()) return s.gauge;
  GaugeChannelOptions incident, transmitted;
  incident.column = s.incident_column;
  incident.file = s.incident_file;
  transmitted.bar = BarSide::kTransmitted;
  transmitted.column = s.transmitted_column;
  transmitted.file = s.transmitted_file;
  return {incident, transmitted};
}

// One gauge's samples as its file holds them, on its own time base.
struct Channel {
  double t0 = 0.0, dt = 0.0;
  std::vector<double> raw;
  std::optional<double> low, high;  // the recorder's range, file units
};

// The channel names of a scope compared as a user writes them: case and spaces aside.
std::string Key(std::string_view name) {
  std::string k;
  for (const char c : name) {
    if (c != ' ') k += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return k;
}

// The channels of a scope export: the trace a gauge's column names (any one of a one-trace
// file), in volts or millivolts as signals.units says.
std::vector<Channel> ScopeChannels(const SignalOptions& s, const std::filesystem::path& file,
                                   ScopeFormat format,
                                   const std::vector<const GaugeChannelOptions*>& gauges) {
  const std::string source = file.string();
  if (!s.Volts()) {
    Bad(source, 0,
        fmt::format("signals.units = \"{}\" for a scope file", core::EnumToString(s.units)),
        "units = \"volt\" or \"millivolt\" (a scope records volts)");
  }
  if (s.time_scale != 1.0)
    Bad(source, 0, "signals.time_scale for a scope file",
        "no time_scale: the scope's header gives seconds");
  const std::vector<ScopeTrace> traces = ReadScopeFile(file, format);
  const double unit = s.units == SignalUnit::kMillivolt ? 1e3 : 1.0;
  std::vector<Channel> out;
  for (const GaugeChannelOptions* g : gauges) {
    const auto it = std::find_if(traces.begin(), traces.end(), [&](const ScopeTrace& t) {
      return Key(t.name) == Key(g->column);
    });
    if (it == traces.end() && traces.size() > 1) {
      std::string names;
      for (const ScopeTrace& t : traces) names += (names.empty() ? "'" : ", '") + t.name + "'";
      Bad(source, 0, fmt::format("no channel '{}' in the scope file", g->column),
          "one of " + names);
    }
    const ScopeTrace& t = it == traces.end() ? traces.front() : *it;
    Channel c{t.t0, t.dt, t.volts, {}, {}};
    for (double& v : c.raw) v *= unit;
    if (t.low) c.low = *t.low * unit;
    if (t.high) c.high = *t.high * unit;
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Channel> CsvChannels(const SignalOptions& s, const std::filesystem::path& file,
                                 const std::vector<const GaugeChannelOptions*>& gauges) {
  core::CsvTable table = core::ReadCsv(file);
  std::vector<double> time = table.TakeColumn(s.time_column);
  std::vector<Channel> out;
  for (const GaugeChannelOptions* g : gauges)
    out.push_back(Channel{0, 0, table.TakeColumn(g->column), {}, {}});
  if (time.size() < kMinSamples) {
    Bad(file.string(), 0, fmt::format("only {} samples", time.size()),
        fmt::format("a record of at least {} samples", kMinSamples));
  }
  for (auto& t : time) t *= s.time_scale;
  CheckUniform(time, table, s.time_column);
  for (Channel& c : out) {
    c.t0 = time.front();
    c.dt = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  }
  return out;
}

std::vector<Channel> RawChannels(const SignalOptions& s, const std::filesystem::path& file,
                                 std::size_t gauges) {
  if (!s.gauge.empty() || gauges != 2) {
    Bad(file.string(), 0, "[[signals.gauge]] or a channel file of its own for a .raw file",
        "the .raw file's own two channels (no [[signals.gauge]])");
  }
  if (s.units != SignalUnit::kVolt) {
    Bad(file.string(), 0,
        fmt::format("signals.units = \"{}\" for a .raw file", core::EnumToString(s.units)),
        "units = \"volt\" (.raw files hold volts)");
  }
  LanlRaw raw = ReadLanlRaw(file);
  return {Channel{raw.t0, raw.dt, std::move(raw.incident), {}, {}},
          Channel{raw.t0, raw.dt, std::move(raw.transmitted), {}, {}}};
}

// The channels of one file, in the order of `gauges` (the gauges that read it).
std::vector<Channel> FileChannels(const SignalOptions& s, const std::filesystem::path& file,
                                  const std::vector<const GaugeChannelOptions*>& gauges) {
  switch (s.format) {
    case SignalFormat::kCsv:
      return CsvChannels(s, file, gauges);
    case SignalFormat::kLanlRaw:
      return RawChannels(s, file, gauges.size());
    case SignalFormat::kTektronixIsf:
      return ScopeChannels(s, file, ScopeFormat::kTektronixIsf, gauges);
    case SignalFormat::kTektronixCsv:
      return ScopeChannels(s, file, ScopeFormat::kTektronixCsv, gauges);
    case SignalFormat::kLecroyTrc:
      return ScopeChannels(s, file, ScopeFormat::kLecroyTrc, gauges);
    case SignalFormat::kPicoscopeCsv:
      return ScopeChannels(s, file, ScopeFormat::kPicoscopeCsv, gauges);
    case SignalFormat::kAuto:
      break;
  }
  if (const std::optional<ScopeFormat> scope = SniffScopeFormat(file))
    return ScopeChannels(s, file, *scope, gauges);
  if (file.extension() == ".raw") return RawChannels(s, file, gauges.size());
  return CsvChannels(s, file, gauges);
}

// The gauges' channels on one time base: the same sample interval, starts a whole number of
// samples apart (channels of one acquisition in files of their own), cut to the time all cover.
void CommonTimeBase(const std::vector<std::filesystem::path>& files, std::vector<Channel>& channels,
                    BarRecord& record) {
  const Channel& ref = channels.front();
  double start = ref.t0, end = ref.t0 + ref.dt * static_cast<double>(ref.raw.size());
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const Channel& c = channels[k];
    const double shift = (c.t0 - ref.t0) / ref.dt;
    if (std::abs(c.dt / ref.dt - 1.0) > 1e-6 || std::abs(shift - std::round(shift)) > 0.01) {
      Bad(files[k].string(), 0,
          fmt::format("its channel samples every {:.6g} s from t = {:.9g} s, the first one's every "
                      "{:.6g} s from {:.9g} s",
                      c.dt, c.t0, ref.dt, ref.t0),
          "channels of one acquisition (one sample interval, starts whole samples apart)");
    }
    start = std::max(start, c.t0);
    end = std::min(end, c.t0 + ref.dt * static_cast<double>(c.raw.size()));
  }
  const auto n = static_cast<std::size_t>(std::max(0.0, std::round((end - start) / ref.dt)));
  record.t0 = start;
  record.dt = ref.dt;
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const auto skip = static_cast<std::size_t>(std::llround((start - channels[k].t0) / ref.dt));
    GaugeSignal& g = record.gauges[k];
    g.raw.assign(channels[k].raw.begin() + static_cast<std::ptrdiff_t>(skip),
                 channels[k].raw.begin() + static_cast<std::ptrdiff_t>(skip + n));
    g.range_low = channels[k].low;
    g.range_high = channels[k].high;
  }
}

// Each gauge's file units to strain, compression positive, and the elastic-range check.
void ToStrain(const ShpbConfig& config, BarRecord& record) {
  const SignalOptions& s = config.signals;
  const double sign = s.compression_positive ? 1.0 : -1.0;
  const std::vector<GaugeChannelOptions> channels = Channels(s);
  for (std::size_t k = 0; k < record.gauges.size(); ++k) {
    GaugeSignal& g = record.gauges[k];
    const GaugeChannelOptions& c = channels[k];
    double factor = sign * s.UnitScale();
    if (s.Volts()) factor *= StrainPerVolt(s.ChainOf(c, config.bars.Of(c.bar).poisson_ratio));
    g.strain.resize(g.raw.size());
    for (std::size_t i = 0; i < g.raw.size(); ++i) g.strain[i] = factor * g.raw[i];
    const std::string name = g.named
                                 ? fmt::format("{} gauge '{}'", core::EnumToString(g.bar), g.column)
                                 : std::string(core::EnumToString(g.bar));
    CheckElastic(g.strain, name.c_str(), config, g.bar, record.source);
  }
}

}  // namespace

BarRecord StrainRecordOf(std::string source, const std::vector<double>& time,
                         std::vector<double> incident, std::vector<double> transmitted) {
  const std::size_t n = time.size();
  if (n < 2 || incident.size() != n || transmitted.size() != n) {
    throw core::InputError(core::Error{core::Location{source, 0, 0, "signals"},
                                       "time, incident and transmitted arrays of " +
                                           std::to_string(n) + ", " +
                                           std::to_string(incident.size()) + " and " +
                                           std::to_string(transmitted.size()) + " samples",
                                       "three arrays of one length, at least 2 samples"});
  }
  const double dt = (time.back() - time.front()) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double expected = time.front() + dt * static_cast<double>(i);
    if (!(std::abs(time[i] - expected) <= 0.5 * dt) || !std::isfinite(incident[i]) ||
        !std::isfinite(transmitted[i])) {
      throw core::InputError(
          core::Error{core::Location{source, static_cast<int>(i), 0, "signals"},
                      "sample " + std::to_string(i) + " is off a uniform time base or not finite",
                      "uniformly sampled times and finite strains"});
    }
  }
  return StrainRecord(std::move(source), time.front(), dt, std::move(incident),
                      std::move(transmitted));
}

BarRecord LoadRecord(const ShpbConfig& config) {
  const SignalOptions& s = config.signals;
  BarRecord record;
  record.source = s.file.string();
  const std::vector<GaugeChannelOptions> channels = Channels(s);
  std::vector<std::filesystem::path> files;
  for (const GaugeChannelOptions& c : channels) {
    GaugeSignal g;
    g.column = c.column;
    g.bar = c.bar;
    g.use = c.use;
    g.named = !s.gauge.empty();
    g.clip_level = c.clip_level ? c.clip_level : s.clip_level;
    record.gauges.push_back(std::move(g));
    files.push_back(c.file.value_or(s.file));
  }
  if (record.source.empty()) record.source = files.front().string();
  // Each file read once, for all the gauges in it.
  std::vector<Channel> read(channels.size());
  std::vector<bool> done(channels.size(), false);
  for (std::size_t k = 0; k < channels.size(); ++k) {
    if (done[k]) continue;
    std::vector<const GaugeChannelOptions*> in_file;
    std::vector<std::size_t> index;
    for (std::size_t j = k; j < channels.size(); ++j) {
      if (files[j] == files[k]) in_file.push_back(&channels[j]), index.push_back(j);
    }
    std::vector<Channel> got = FileChannels(s, files[k], in_file);
    for (std::size_t j = 0; j < index.size(); ++j) {
      read[index[j]] = std::move(got[j]);
      done[index[j]] = true;
    }
  }
  CommonTimeBase(files, read, record);
  if (record.gauges[0].raw.size() < kMinSamples) {
    Bad(record.source, 0, fmt::format("only {} samples", record.gauges[0].raw.size()),
        fmt::format("a record of at least {} samples", kMinSamples));
  }
  record.raw_unit = s.units == SignalUnit::kVolt        ? "V"
                    : s.units == SignalUnit::kMillivolt ? "mV"
                                                        : std::string(core::EnumToString(s.units));
  ToStrain(config, record);
  record.Average();
  return record;
}

}  // namespace rocklab::shpb
