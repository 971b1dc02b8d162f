#include "shpb/scope.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace rocklab::shpb {

namespace {

[[noreturn]] void Bad(const std::filesystem::path& file, int line, std::string what,
                      std::string expected) {
  throw core::InputError(core::Error{core::Location{file.string(), line, 0, {}}, std::move(what),
                                     std::move(expected)});
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() &&
         (s.front() == ' ' || s.front() == '\t' || s.front() == '"' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '"' ||
                        s.back() == '\r' || s.back() == '\n')) {
    s.remove_suffix(1);
  }
  return s;
}

std::optional<double> Number(std::string_view s, bool decimal_comma = false) {
  std::string text(Trim(s));
  if (decimal_comma) std::replace(text.begin(), text.end(), ',', '.');
  const char* first = text.data();
  const char* last = first + text.size();
  if (first < last && *first == '+') ++first;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || first == last) return std::nullopt;
  return v;
}

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back(line);
    start = end + 1;
  }
  return out;
}

std::vector<std::string_view> Cells(std::string_view line, char delimiter) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(delimiter, start);
    out.push_back(Trim(
        line.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return out;
}

// A uniform time column: t0 and dt, every sample within half a sample of the grid.
void TimeBase(const std::filesystem::path& file, const std::vector<double>& time, int first_line,
              ScopeTrace& t) {
  if (time.size() < 2) Bad(file, first_line, "fewer than two samples", "a waveform of samples");
  t.t0 = time.front();
  t.dt = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  if (!(t.dt > 0))
    Bad(file, first_line, "the time column does not increase", "times in increasing order");
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (std::abs(time[i] - (t.t0 + t.dt * static_cast<double>(i))) > 0.5 * t.dt) {
      Bad(file, first_line + static_cast<int>(i),
          fmt::format("time {:.9g} s is off the uniform {:.6g} s grid", time[i], t.dt),
          "uniformly sampled times (a gap or a repeated row?)");
    }
  }
}

// ---------------------------------------------------------------- Tektronix .isf

// The preamble's fields by their long names; the short forms (YMU for YMULT) map onto them.
std::map<std::string, std::string> IsfPreamble(std::string_view text) {
  static const std::map<std::string, std::string> kShort = {
      {"BYT_N", "BYT_NR"}, {"BIT_N", "BIT_NR"}, {"ENC", "ENCDG"}, {"BN_F", "BN_FMT"},
      {"BYT_O", "BYT_OR"}, {"NR_P", "NR_PT"},   {"XIN", "XINCR"}, {"PT_O", "PT_OFF"},
      {"XZE", "XZERO"},    {"YMU", "YMULT"},    {"YOF", "YOFF"},  {"YZE", "YZERO"},
      {"XUN", "XUNIT"},    {"YUN", "YUNIT"},    {"WFI", "WFID"},  {"PT_F", "PT_FMT"}};
  std::map<std::string, std::string> fields;
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] == '"') quoted = !quoted;
    if (i < text.size() && (quoted || text[i] != ';')) continue;
    std::string_view item = Trim(text.substr(start, i - start));
    start = i + 1;
    const std::size_t space = item.find(' ');
    if (space == std::string_view::npos) continue;
    std::string key = Upper(item.substr(0, space));
    key = key.substr(key.rfind(':') == std::string::npos ? 0 : key.rfind(':') + 1);
    if (const auto it = kShort.find(key); it != kShort.end()) key = it->second;
    fields[key] = std::string(Trim(item.substr(space + 1)));
  }
  return fields;
}

// The trace's name from WFID ("Ch1, DC coupling, ..."): its first part, upper case, no spaces.
std::string IsfName(const std::map<std::string, std::string>& f,
                    const std::filesystem::path& path) {
  const auto it = f.find("WFID");
  if (it == f.end() || it->second.empty()) return path.stem().string();
  std::string name = Upper(Trim(it->second.substr(0, it->second.find(','))));
  name.erase(std::remove(name.begin(), name.end(), ' '), name.end());
  return name;
}

std::vector<double> IsfCodes(const std::filesystem::path& path, std::string_view text,
                             std::size_t curve, const std::map<std::string, std::string>& f,
                             int bytes) {
  const std::string encoding = Upper(f.count("ENCDG") ? f.at("ENCDG") : "BIN");
  std::vector<double> codes;
  std::size_t at = text.find_first_not_of(' ', text.find(' ', curve));
  if (at == std::string_view::npos)
    Bad(path, 0, "the CURVE block is empty", "samples after :CURVE");
  if (encoding.rfind("ASC", 0) == 0) {
    for (std::string_view cell : Cells(Trim(text.substr(at)), ',')) {
      const std::optional<double> v = Number(cell);
      if (!v)
        Bad(path, 0, fmt::format("ASCII CURVE value '{}'", cell), "integers separated by commas");
      codes.push_back(*v);
    }
    return codes;
  }
  if (text[at] != '#' || at + 2 > text.size() ||
      !std::isdigit(static_cast<unsigned char>(text[at + 1]))) {
    Bad(path, 0, "the CURVE block does not start with #<digits><byte count>",
        "a binary block as the scope writes it");
  }
  const int digits = text[at + 1] - '0';
  std::size_t count = text.size() - (at + 2);
  if (digits > 0) {
    const std::optional<double> n = Number(text.substr(at + 2, static_cast<std::size_t>(digits)));
    if (!n || *n < 0)
      Bad(path, 0, "the CURVE block's byte count is not a number", "#<digits><byte count>");
    count = static_cast<std::size_t>(*n);
  }
  const std::size_t begin = at + 2 + static_cast<std::size_t>(digits);
  if (begin + count > text.size()) {
    Bad(path, 0,
        fmt::format("the CURVE block announces {} bytes, the file holds {}", count,
                    text.size() - std::min(begin, text.size())),
        "a whole file (was the transfer cut?)");
  }
  const bool msb = Upper(f.count("BYT_OR") ? f.at("BYT_OR") : "MSB") == "MSB";
  const bool is_signed = Upper(f.count("BN_FMT") ? f.at("BN_FMT") : "RI") == "RI";
  const auto* p = reinterpret_cast<const unsigned char*>(text.data() + begin);
  const std::size_t n = count / static_cast<std::size_t>(bytes);
  codes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* s = p + i * static_cast<std::size_t>(bytes);
    if (bytes == 1) {
      codes[i] = is_signed ? static_cast<double>(static_cast<std::int8_t>(s[0]))
                           : static_cast<double>(s[0]);
    } else {
      const auto u = static_cast<std::uint16_t>(msb ? (s[0] << 8) | s[1] : (s[1] << 8) | s[0]);
      codes[i] =
          is_signed ? static_cast<double>(static_cast<std::int16_t>(u)) : static_cast<double>(u);
    }
  }
  return codes;
}

// ---------------------------------------------------------------- LeCroy .trc

class TrcDescriptor {
 public:
  TrcDescriptor(std::string_view bytes, std::size_t at, bool little)
      : b_(bytes), at_(at), little_(little) {}
  template <class T>
  T Get(std::size_t offset) const {
    std::array<unsigned char, sizeof(T)> raw{};
    std::memcpy(raw.data(), b_.data() + at_ + offset, sizeof(T));
    if (little_ != (std::endian::native == std::endian::little))
      std::reverse(raw.begin(), raw.end());
    T v;
    std::memcpy(&v, raw.data(), sizeof(T));
    return v;
  }
  std::string Text(std::size_t offset, std::size_t length) const {
    std::string s(b_.substr(at_ + offset, length));
    s = s.substr(0, s.find('\0'));
    return std::string(Trim(s));
  }

 private:
  std::string_view b_;
  std::size_t at_;
  bool little_;
};

// ---------------------------------------------------------------- PicoScope .csv

double TimeUnit(std::string_view unit) {
  const std::string u(Trim(unit));
  if (u == "(s)") return 1.0;
  if (u == "(ms)") return 1e-3;
  if (u == "(us)" || u == "(\xC2\xB5s)" || u == "(\xB5s)" || u == "(\xCE\xBCs)") return 1e-6;
  if (u == "(ns)") return 1e-9;
  return 0.0;
}

double VoltUnit(std::string_view unit) {
  const std::string u(Trim(unit));
  if (u == "(V)") return 1.0;
  if (u == "(mV)") return 1e-3;
  if (u == "(uV)" || u == "(\xC2\xB5V)" || u == "(\xB5V)" || u == "(\xCE\xBCV)") return 1e-6;
  return 0.0;
}

// +1 or -1 for PicoScope's over-range marks ("∞", "-∞", "Infinity", "inf"), 0 otherwise.
int OverRange(std::string_view cell) {
  std::string c = Upper(Trim(cell));
  int sign = 1;
  if (!c.empty() && (c[0] == '-' || c[0] == '+')) {
    sign = c[0] == '-' ? -1 : 1;
    c.erase(0, 1);
  }
  return c == "\xE2\x88\x9E" || c == "INF" || c == "INFINITY" ? sign : 0;
}

char Delimiter(std::string_view line) {
  for (const char d : {'\t', ';', ','}) {
    if (line.find(d) != std::string_view::npos) return d;
  }
  return ',';
}

}  // namespace

std::vector<ScopeTrace> ReadTektronixIsf(const std::filesystem::path& path) {
  const std::string text = core::ReadInputFile(path, "Tektronix .isf file");
  std::size_t curve = Upper(text.substr(0, std::min<std::size_t>(text.size(), 4096))).find(":CURV");
  if (curve == std::string::npos)
    Bad(path, 0, "no :CURVE block in the first 4 kB",
        "a Tektronix .isf file (WFMPRE preamble, then :CURVE)");
  const std::map<std::string, std::string> f = IsfPreamble(std::string_view(text).substr(0, curve));
  const auto number = [&](const char* key, std::optional<double> fallback = std::nullopt) {
    const auto it = f.find(key);
    const std::optional<double> v = it == f.end() ? fallback : Number(it->second);
    if (!v || !std::isfinite(*v))
      Bad(path, 0, fmt::format("preamble field {} missing or not a number", key),
          "the WFMPRE fields a scope writes");
    return *v;
  };
  const auto unit = [&](const char* key, const char* expected) {
    const auto it = f.find(key);
    if (it != f.end() && Upper(it->second) != expected) {
      Bad(path, 0, fmt::format("{} \"{}\"", key, it->second),
          fmt::format("\"{}\" (gauge channels in volts on a time axis)", expected));
    }
  };
  unit("XUNIT", "S");
  unit("YUNIT", "V");
  if (f.count("PT_FMT") && Upper(f.at("PT_FMT")) == "ENV")
    Bad(path, 0, "an envelope trace (PT_FMT ENV)", "a sampled trace (PT_FMT Y)");
  const int bytes = static_cast<int>(number("BYT_NR", 1.0));
  if (bytes != 1 && bytes != 2)
    Bad(path, 0, fmt::format("BYT_NR {}", bytes), "1 or 2 bytes a sample");
  const std::vector<double> codes = IsfCodes(path, text, curve, f, bytes);
  const double ymult = number("YMULT"), yoff = number("YOFF", 0.0), yzero = number("YZERO", 0.0);
  ScopeTrace t;
  t.name = IsfName(f, path);
  t.dt = number("XINCR");
  t.t0 = number("XZERO", 0.0) - number("PT_OFF", 0.0) * t.dt;
  if (!(t.dt > 0)) Bad(path, 0, fmt::format("XINCR {}", t.dt), "a positive sample interval");
  if (f.count("NR_PT") && number("NR_PT") != static_cast<double>(codes.size())) {
    Bad(path, 0,
        fmt::format("NR_PT {} but the CURVE block holds {} samples", f.at("NR_PT"), codes.size()),
        "a whole file");
  }
  t.volts.resize(codes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) t.volts[i] = (codes[i] - yoff) * ymult + yzero;
  // The ADC's extreme codes are where it clipped (an 8-bit ADC's in the high byte of 16-bit data).
  const bool is_signed = Upper(f.count("BN_FMT") ? f.at("BN_FMT") : "RI") == "RI";
  const double top = bytes == 1 ? (is_signed ? 127.0 : 255.0) : (is_signed ? 32512.0 : 65280.0);
  const double bottom = is_signed ? (bytes == 1 ? -128.0 : -32768.0) : 0.0;
  const double a = (bottom - yoff) * ymult + yzero, b = (top - yoff) * ymult + yzero;
  t.low = std::min(a, b);
  t.high = std::max(a, b);
  return {t};
}

std::vector<ScopeTrace> ReadLecroyTrc(const std::filesystem::path& path) {
  const std::string bytes = core::ReadInputFile(path, "LeCroy .trc file");
  const std::size_t at = bytes.substr(0, std::min<std::size_t>(bytes.size(), 64)).find("WAVEDESC");
  if (at == std::string::npos || at + 346 > bytes.size())
    Bad(path, 0, "no WAVEDESC block at the start", "a LeCroy .trc file");
  const bool little = bytes[at + 34] == 1 || bytes[at + 35] == 1;  // COMM_ORDER: 1 = LOFIRST
  const TrcDescriptor d(bytes, at, little);
  const std::string tmpl = d.Text(16, 16);
  if (tmpl.rfind("LECROY_2", 0) != 0)
    Bad(path, 0, fmt::format("template '{}'", tmpl), "LECROY_2_x (LECROY_2_3 and its kin)");
  const int comm_type = d.Get<std::int16_t>(32);
  const auto len = [&](std::size_t offset) {
    return static_cast<std::size_t>(std::max<std::int32_t>(0, d.Get<std::int32_t>(offset)));
  };
  const std::size_t data = at + len(36) + len(40) + len(44) + len(48) + len(52) + len(56);
  const std::size_t array = len(60);
  const int record_type = d.Get<std::int16_t>(316);
  if (record_type != 0 && record_type != 1 && record_type != 8) {
    Bad(path, 0, fmt::format("record type {} (not a single sweep)", record_type),
        "a single-sweep or RIS trace (not sequence, extrema or peak detect)");
  }
  if (d.Get<std::int32_t>(144) > 1)
    Bad(path, 0, "a sequence of several segments", "one segment a file");
  if (data + array > bytes.size()) {
    Bad(path, 0,
        fmt::format("the data array announces {} bytes, the file holds {}", array,
                    bytes.size() - std::min(data, bytes.size())),
        "a whole file (was the transfer cut?)");
  }
  const std::string vunit = Upper(d.Text(196, 48));
  if (!vunit.empty() && vunit != "V")
    Bad(path, 0, fmt::format("vertical unit '{}'", vunit), "volts (V)");
  const double gain = d.Get<float>(156), offset = d.Get<float>(160);
  ScopeTrace t;
  t.name = d.Text(96, 16);
  if (t.name.empty()) t.name = fmt::format("C{}", d.Get<std::int16_t>(344) + 1);
  t.dt = d.Get<float>(176);
  t.t0 = d.Get<double>(180);
  if (!(t.dt > 0))
    Bad(path, 0, fmt::format("HORIZ_INTERVAL {}", t.dt), "a positive sample interval");
  const std::size_t width = comm_type == 1 ? 2 : 1;
  t.volts.resize(array / width);
  for (std::size_t i = 0; i < t.volts.size(); ++i) {
    const double code =
        width == 1
            ? static_cast<double>(static_cast<std::int8_t>(bytes[data + i]))
            : static_cast<double>(TrcDescriptor(bytes, data + 2 * i, little).Get<std::int16_t>(0));
    t.volts[i] = gain * code - offset;
  }
  // MAX_VALUE and MIN_VALUE are the grid's edges in ADC codes.
  const double hi = d.Get<float>(164), lo = d.Get<float>(168);
  if (hi > lo) {
    t.low = std::min(gain * lo - offset, gain * hi - offset);
    t.high = std::max(gain * lo - offset, gain * hi - offset);
  }
  return {t};
}

std::vector<ScopeTrace> ReadPicoscopeCsv(const std::filesystem::path& path) {
  const std::string text = core::ReadInputFile(path, "PicoScope .csv file");
  const std::vector<std::string_view> lines = Lines(text);
  if (lines.size() < 4)
    Bad(path, static_cast<int>(lines.size()), "the file ends in its header",
        "a channel row, a units row, then samples");
  const char delim = Delimiter(lines[0]);
  const std::vector<std::string_view> names = Cells(lines[0], delim),
                                      units = Cells(lines[1], delim);
  if (names.size() < 2 || units.size() != names.size()) {
    Bad(path, 2, "the units row does not match the channel row",
        "Time,Channel A,... over (ms),(V),...");
  }
  const double time_unit = TimeUnit(units[0]);
  if (time_unit == 0.0)
    Bad(path, 2, fmt::format("time unit '{}'", units[0]), "(s), (ms), (us) or (ns)");
  std::vector<ScopeTrace> traces(names.size() - 1);
  std::vector<double> scale(traces.size());
  for (std::size_t c = 0; c < traces.size(); ++c) {
    traces[c].name = std::string(names[c + 1]);
    scale[c] = VoltUnit(units[c + 1]);
    if (scale[c] == 0.0)
      Bad(path, 2, fmt::format("unit '{}' of {}", units[c + 1], names[c + 1]), "(V), (mV) or (uV)");
  }
  std::vector<double> time;
  std::vector<std::vector<int>> over(traces.size());
  int first = 0;
  for (std::size_t l = 2; l < lines.size(); ++l) {
    if (Trim(lines[l]).empty()) continue;
    if (first == 0) first = static_cast<int>(l) + 1;
    const bool comma = delim != ',' && lines[l].find(',') != std::string_view::npos;
    const std::vector<std::string_view> cells = Cells(lines[l], delim);
    if (cells.size() != names.size())
      Bad(path, static_cast<int>(l) + 1, fmt::format("{} cells", cells.size()),
          fmt::format("{}", names.size()));
    const std::optional<double> tv = Number(cells[0], comma);
    if (!tv) Bad(path, static_cast<int>(l) + 1, fmt::format("time '{}'", cells[0]), "a number");
    time.push_back(*tv * time_unit);
    for (std::size_t c = 0; c < traces.size(); ++c) {
      const int mark = OverRange(cells[c + 1]);
      const std::optional<double> v =
          mark ? std::optional<double>(0.0) : Number(cells[c + 1], comma);
      if (!v)
        Bad(path, static_cast<int>(l) + 1, fmt::format("{} value '{}'", names[c + 1], cells[c + 1]),
            "a number or an over-range mark");
      traces[c].volts.push_back(*v * scale[c]);
      over[c].push_back(mark);
    }
  }
  ScopeTrace base;
  TimeBase(path, time, first, base);
  for (std::size_t c = 0; c < traces.size(); ++c) {
    ScopeTrace& t = traces[c];
    t.t0 = base.t0;
    t.dt = base.dt;
    // An over-range sample sits at the range's edge: the channel's extreme finite value there.
    double hi = -INFINITY, lo = INFINITY;
    for (std::size_t i = 0; i < t.volts.size(); ++i) {
      if (over[c][i] == 0) hi = std::max(hi, t.volts[i]), lo = std::min(lo, t.volts[i]);
    }
    for (std::size_t i = 0; i < t.volts.size(); ++i) {
      if (over[c][i] > 0) t.volts[i] = t.high.emplace(std::isfinite(hi) ? hi : 0.0);
      if (over[c][i] < 0) t.volts[i] = t.low.emplace(std::isfinite(lo) ? lo : 0.0);
    }
  }
  return traces;
}

std::vector<ScopeTrace> ReadTektronixCsv(const std::filesystem::path& path) {
  const std::string text = core::ReadInputFile(path, "Tektronix .csv file");
  const std::vector<std::string_view> lines = Lines(text);
  std::map<std::string, std::string> header;
  std::vector<double> time;
  std::vector<ScopeTrace> traces;
  std::size_t table = lines.size();
  for (std::size_t l = 0; l < std::min<std::size_t>(lines.size(), 40) && table == lines.size();
       ++l) {
    const std::vector<std::string_view> cells = Cells(lines[l], ',');
    if (Upper(cells[0]) == "TIME" && l > 0) table = l;
  }
  int first = 0;
  if (table < lines.size()) {  // a header of key,value rows, then TIME,CH1,CH2,...
    const std::vector<std::string_view> names = Cells(lines[table], ',');
    for (std::size_t c = 1; c < names.size(); ++c) {
      if (!names[c].empty()) traces.push_back(ScopeTrace{std::string(names[c]), 0, 0, {}, {}, {}});
    }
    for (std::size_t l = 0; l < table; ++l) {
      const std::vector<std::string_view> cells = Cells(lines[l], ',');
      if (cells.size() >= 2) header[Upper(cells[0])] = Upper(cells[1]);
    }
    for (std::size_t l = table + 1; l < lines.size(); ++l) {
      if (Trim(lines[l]).empty()) continue;
      if (first == 0) first = static_cast<int>(l) + 1;
      const std::vector<std::string_view> cells = Cells(lines[l], ',');
      const std::optional<double> tv = Number(cells[0]);
      if (!tv || cells.size() < traces.size() + 1)
        Bad(path, static_cast<int>(l) + 1, "a row that is not time and samples", "numbers");
      time.push_back(*tv);
      for (std::size_t c = 0; c < traces.size(); ++c) {
        const std::optional<double> v = Number(cells[c + 1]);
        if (!v)
          Bad(path, static_cast<int>(l) + 1,
              fmt::format("{} value '{}'", traces[c].name, cells[c + 1]), "a number");
        traces[c].volts.push_back(*v);
      }
    }
  } else {  // the TDS layout: label, value, unit in columns 1-3 of the first rows; time, volts in
            // 4-5
    traces.push_back(ScopeTrace{path.stem().string(), 0, 0, {}, {}, {}});
    for (std::size_t l = 0; l < lines.size(); ++l) {
      if (Trim(lines[l]).empty()) continue;
      const std::vector<std::string_view> cells = Cells(lines[l], ',');
      if (cells.size() < 5)
        Bad(path, static_cast<int>(l) + 1, fmt::format("{} cells", cells.size()),
            "at least 5 (label, value, unit, time, volts)");
      if (!cells[0].empty()) header[Upper(cells[0])] = Upper(cells[1]);
      const std::optional<double> tv = Number(cells[3]), v = Number(cells[4]);
      if (!tv || !v)
        Bad(path, static_cast<int>(l) + 1, fmt::format("time '{}', value '{}'", cells[3], cells[4]),
            "numbers in columns 4 and 5");
      if (first == 0) first = static_cast<int>(l) + 1;
      time.push_back(*tv);
      traces[0].volts.push_back(*v);
    }
    if (header.count("SOURCE")) traces[0].name = header["SOURCE"];
  }
  if (header.count("VERTICAL UNITS") && header["VERTICAL UNITS"] != "V") {
    Bad(path, 0, fmt::format("vertical units '{}'", header["VERTICAL UNITS"]), "volts (V)");
  }
  if (header.count("HORIZONTAL UNITS") && header["HORIZONTAL UNITS"] != "S") {
    Bad(path, 0, fmt::format("horizontal units '{}'", header["HORIZONTAL UNITS"]), "seconds (s)");
  }
  if (traces.empty()) Bad(path, 0, "no channel columns", "TIME,CH1,...");
  ScopeTrace base;
  TimeBase(path, time, first, base);
  for (ScopeTrace& t : traces) t.t0 = base.t0, t.dt = base.dt;
  return traces;
}

std::optional<ScopeFormat> SniffScopeFormat(const std::filesystem::path& path) {
  std::string ext = Upper(path.extension().string());
  if (ext == ".ISF") return ScopeFormat::kTektronixIsf;
  if (ext == ".TRC") return ScopeFormat::kLecroyTrc;
  if (ext != ".CSV" && ext != ".TXT") return std::nullopt;
  core::CheckInputFile(path, "signal file");
  const core::MappedInput in(path, "signal file");
  const std::vector<std::string_view> lines = Lines(in.text().substr(0, 4096));
  if (lines.size() < 2) return std::nullopt;
  const std::vector<std::string_view> first = Cells(lines[0], Delimiter(lines[0]));
  const std::vector<std::string_view> second = Cells(lines[1], Delimiter(lines[0]));
  if (Upper(first[0]) == "TIME" && !second.empty() && !second[0].empty() && second[0][0] == '(')
    return ScopeFormat::kPicoscopeCsv;
  if (Upper(first[0]) == "RECORD LENGTH") return ScopeFormat::kTektronixCsv;
  if (Upper(first[0]) == "MODEL") return ScopeFormat::kTektronixCsv;
  return std::nullopt;
}

std::vector<ScopeTrace> ReadScopeFile(const std::filesystem::path& path, ScopeFormat format) {
  std::vector<ScopeTrace> traces;
  switch (format) {
    case ScopeFormat::kTektronixIsf:
      traces = ReadTektronixIsf(path);
      break;
    case ScopeFormat::kTektronixCsv:
      traces = ReadTektronixCsv(path);
      break;
    case ScopeFormat::kLecroyTrc:
      traces = ReadLecroyTrc(path);
      break;
    case ScopeFormat::kPicoscopeCsv:
      traces = ReadPicoscopeCsv(path);
      break;
  }
  for (const ScopeTrace& t : traces) {
    if (t.volts.size() < 2)
      Bad(path, 0, fmt::format("trace '{}' holds {} samples", t.name, t.volts.size()),
          "a waveform");
    for (std::size_t i = 0; i < t.volts.size(); ++i) {
      if (!std::isfinite(t.volts[i]))
        Bad(path, 0, fmt::format("trace '{}' sample {} is not finite", t.name, i),
            "finite samples");
    }
  }
  return traces;
}

}  // namespace rocklab::shpb
