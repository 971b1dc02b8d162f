// Oscilloscope exports as they come off the lab's scope, each with its own time base and units:
// Tektronix .isf (the WFMPRE preamble and a binary or ASCII CURVE block) and Tektronix .csv
// (the TDS one-channel layout, or a TIME,CH1,... table under a header), LeCroy .trc (the
// LECROY_2_x WAVEDESC descriptor and its data array) and PicoScope .csv (a channel row, a units
// row in parentheses, infinities where a channel went over its range).
//
// Every trace is read in volts on t0 + i dt, with the recorder's range where the file tells it:
// the ADC's extreme codes (Tektronix), the grid edges (LeCroy), the over-range marks (PicoScope).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rocklab::shpb {

enum class ScopeFormat { kTektronixIsf, kTektronixCsv, kLecroyTrc, kPicoscopeCsv };

struct ScopeTrace {
  std::string name;           // "CH1", "Channel A", the trace label or the file's stem
  double t0 = 0.0;            // s, time of sample 0 (from the trigger)
  double dt = 0.0;            // s
  std::vector<double> volts;  // V
  // The recorder's range in volts: samples at or beyond an edge were clipped by it. Unset when
  // the file does not tell it.
  std::optional<double> low, high;
};

// The format of `path` from its extension and, for .csv/.txt, its first lines; nullopt for a
// plain CSV table (time and gauge columns) or a file of another kind.
std::optional<ScopeFormat> SniffScopeFormat(const std::filesystem::path& path);

// Every trace of a scope file of `format`. A file that does not follow the format, a truncated
// data block, a unit other than volts and seconds, or a non-finite sample is an InputError
// naming the file and what is wrong.
std::vector<ScopeTrace> ReadScopeFile(const std::filesystem::path& path, ScopeFormat format);

std::vector<ScopeTrace> ReadTektronixIsf(const std::filesystem::path& path);
std::vector<ScopeTrace> ReadTektronixCsv(const std::filesystem::path& path);
std::vector<ScopeTrace> ReadLecroyTrc(const std::filesystem::path& path);
std::vector<ScopeTrace> ReadPicoscopeCsv(const std::filesystem::path& path);

// Writers of the same formats, as the scopes write them, for virtual records and tests: each
// trace quantised to `bits` over its range [low, high] (required for the binary formats).
// Tektronix .isf: one trace, 2-byte big-endian signed codes with the long WFMPRE keys, or 1-byte
// with the short keys (YMU, XIN) as the TDS scopes write them. LeCroy .trc: one trace,
// LECROY_2_3, little-endian 16-bit words behind the "#9" length prefix. PicoScope .csv: several
// traces on one time base, time in us and volts in mV, over-range samples as -∞ / ∞. Tektronix
// .csv: a Model header, then TIME,CH1,...
void WriteTektronixIsf(const std::filesystem::path& path, const ScopeTrace& trace, int bytes);
void WriteLecroyTrc(const std::filesystem::path& path, const ScopeTrace& trace);
void WritePicoscopeCsv(const std::filesystem::path& path, const std::vector<ScopeTrace>& traces);
void WriteTektronixCsv(const std::filesystem::path& path, const std::vector<ScopeTrace>& traces);

}  // namespace rocklab::shpb
