// The scope files' writers (shpb/scope.hpp): the formats the readers take, written as the
// instruments write them, for virtual records and the readers' tests.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "core/error.hpp"
#include "shpb/scope.hpp"

namespace rocklab::shpb {

namespace {

// A trace's samples as ADC codes: its range [low, high] spans the codes [bottom, top], so
// v = low + (code - bottom) lsb, and what lies beyond the range sits at an extreme code.
struct Quantiser {
  double low = 0.0, lsb = 0.0;
  long bottom = 0, top = 0;
  Quantiser(const ScopeTrace& t, long bottom_code, long top_code)
      : bottom(bottom_code), top(top_code) {
    if (!t.low || !t.high || !(*t.high > *t.low)) {
      throw core::InputError(
          core::Error{core::Location{}, "a scope trace written without its range", "low < high"});
    }
    low = *t.low;
    lsb = (*t.high - *t.low) / static_cast<double>(top - bottom);
  }
  long Code(double v) const {
    return std::clamp(std::lround((v - low) / lsb) + bottom, bottom, top);
  }
};

void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out)
    throw core::InputError(core::Error{core::Location{path.string(), 0, 0, {}},
                                       "cannot write the scope file", "a writable folder"});
}

template <class T>
void Put(std::string& b, std::size_t at, T v) {
  static_assert(std::endian::native == std::endian::little);
  std::memcpy(b.data() + at, &v, sizeof(T));
}

}  // namespace

void WriteTektronixIsf(const std::filesystem::path& path, const ScopeTrace& t, int bytes) {
  // An 8-bit ADC's codes, or 16-bit data whose top is the 8-bit ADC's top in the high byte.
  const Quantiser q(t, bytes == 2 ? -32768 : -128, bytes == 2 ? 32512 : 127);
  const bool long_keys = bytes == 2;
  std::string head =
      long_keys
          ? fmt::format(
                ":WFMPRE:BYT_NR 2;BIT_NR 16;ENCDG BIN;BN_FMT RI;BYT_OR MSB;NR_PT {};WFID \"{}, DC "
                "coupling, "
                "1.0E0 V/div, 1.0E-4 s/div, {} points, Sample mode\";PT_FMT Y;XINCR {:.10E};PT_OFF "
                "0;"
                "XZERO {:.10E};XUNIT \"s\";YMULT {:.10E};YZERO {:.10E};YOFF {};YUNIT \"V\";:CURVE ",
                t.volts.size(), t.name, t.volts.size(), t.dt, t.t0, q.lsb, q.low, q.bottom)
          : fmt::format(
                ":WFMP:BYT_N 1;BIT_N 8;ENC BIN;BN_F RI;BYT_O MSB;WFI \"{}, DC coupling\";NR_P "
                "{};PT_F Y;"
                "XUN \"s\";XIN {:.10E};XZE {:.10E};PT_O 0;YUN \"V\";YMU {:.10E};YOF {};YZE "
                "{:.10E};:CURV ",
                t.name, t.volts.size(), t.dt, t.t0, q.lsb, q.bottom, q.low);
  const std::string count = std::to_string(t.volts.size() * static_cast<std::size_t>(bytes));
  std::string out = head + "#" + std::to_string(count.size()) + count;
  for (const double v : t.volts) {
    const long code = q.Code(v);
    if (bytes == 2) out += static_cast<char>((code >> 8) & 0xFF);
    out += static_cast<char>(code & 0xFF);
  }
  WriteBytes(path, out + "\n");
}

void WriteLecroyTrc(const std::filesystem::path& path, const ScopeTrace& t) {
  const Quantiser q(t, -32768, 32767);
  std::string d(346, '\0');
  std::memcpy(d.data(), "WAVEDESC", 8);
  std::memcpy(d.data() + 16, "LECROY_2_3", 10);
  Put<std::int16_t>(d, 32, 1);  // word data
  Put<std::int16_t>(d, 34, 1);  // LOFIRST
  Put<std::int32_t>(d, 36, 346);
  Put<std::int32_t>(d, 60, static_cast<std::int32_t>(2 * t.volts.size()));
  std::memcpy(d.data() + 76, "LECROYHDO4104", 13);
  std::memcpy(d.data() + 96, t.name.data(), std::min<std::size_t>(t.name.size(), 15));
  Put<std::int32_t>(d, 116, static_cast<std::int32_t>(t.volts.size()));
  Put<std::int32_t>(d, 144, 1);
  Put<float>(d, 156, static_cast<float>(q.lsb));
  Put<float>(d, 160,
             static_cast<float>(static_cast<double>(q.bottom) * q.lsb -
                                q.low));  // value = gain x code - offset
  Put<float>(d, 164, static_cast<float>(q.top));
  Put<float>(d, 168, static_cast<float>(q.bottom));
  Put<std::int16_t>(d, 172, 16);
  Put<float>(d, 176, static_cast<float>(t.dt));
  Put<double>(d, 180, t.t0);
  std::memcpy(d.data() + 196, "V", 1);
  std::memcpy(d.data() + 244, "S", 1);
  std::string data(2 * t.volts.size(), '\0');
  for (std::size_t i = 0; i < t.volts.size(); ++i)
    Put<std::int16_t>(data, 2 * i, static_cast<std::int16_t>(q.Code(t.volts[i])));
  WriteBytes(path, fmt::format("#9{:09d}", d.size() + data.size()) + d + data);
}

void WritePicoscopeCsv(const std::filesystem::path& path, const std::vector<ScopeTrace>& traces) {
  std::string out = "Time";
  std::string units = "(us)";
  for (const ScopeTrace& t : traces) out += ",Channel " + t.name, units += ",(mV)";
  out += "\n" + units + "\n\n";
  const ScopeTrace& ref = traces.front();
  for (std::size_t i = 0; i < ref.volts.size(); ++i) {
    out += fmt::format("{:.8f}", 1e6 * (ref.t0 + ref.dt * static_cast<double>(i)));
    for (const ScopeTrace& t : traces) {
      const double v = t.volts[i];
      if (t.high && v >= *t.high) {
        out += ",\xE2\x88\x9E";
      } else if (t.low && v <= *t.low) {
        out += ",-\xE2\x88\x9E";
      } else {
        out += fmt::format(",{:.6g}", 1e3 * v);
      }
    }
    out += "\n";
  }
  WriteBytes(path, out);
}

void WriteTektronixCsv(const std::filesystem::path& path, const std::vector<ScopeTrace>& traces) {
  std::string out =
      "Model,MSO44\nFirmware Version,1.40\n\nWaveform Type,ANALOG\nHorizontal Units,s\nVertical "
      "Units,V\n";
  out += fmt::format("Sample Interval,{:.6E}\nRecord Length,{}\n\nTIME", traces.front().dt,
                     traces.front().volts.size());
  for (const ScopeTrace& t : traces) out += "," + t.name;
  out += "\n";
  const ScopeTrace& ref = traces.front();
  for (std::size_t i = 0; i < ref.volts.size(); ++i) {
    out += fmt::format("{:.10E}", ref.t0 + ref.dt * static_cast<double>(i));
    for (const ScopeTrace& t : traces) out += fmt::format(",{:.6E}", t.volts[i]);
    out += "\n";
  }
  WriteBytes(path, out);
}

}  // namespace rocklab::shpb
