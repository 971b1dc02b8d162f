#include "core/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/suggest.hpp"

namespace rocklab::core {

namespace {

// Units recognised after a final underscore ("time_s"). Longer lab spellings first.
constexpr std::array<std::string_view, 34> kKnownUnits = {
    "s",   "ms", "us", "ns", "Pa",    "kPa", "MPa", "GPa", "N",   "kN",  "m",  "mm",
    "um",  "V",  "mV", "uV", "J",     "kg",  "K",   "px",  "deg", "rad", "Hz", "kHz",
    "MHz", "W",  "A",  "mA", "kg_m3", "m_s", "N_m", "fps", "pct", "ohm"};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

void Split(std::string_view line, char delimiter, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(delimiter, start);
    if (pos == std::string_view::npos) {
      out.push_back(Trim(line.substr(start)));
      return;
    }
    out.push_back(Trim(line.substr(start, pos - start)));
    start = pos + 1;
  }
}

// Parses a whole cell as a double; false when any character is left over.
bool ParseNumber(std::string_view cell, bool decimal_comma, std::string& scratch, double& out) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty()) return false;
  if (decimal_comma && cell.find(',') != std::string_view::npos) {
    scratch.assign(cell);
    std::replace(scratch.begin(), scratch.end(), ',', '.');
    cell = scratch;
  }
  const char* first = cell.data();
  const char* last = first + cell.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range && ptr == last) {
    // from_chars refuses underflow to a denormal and overflow alike; strtod tells them apart.
    out = std::strtod(std::string(cell).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && ptr == last;
}

char DetectDelimiter(std::string_view header, std::string_view first_row) {
  for (char d : {'\t', ';', ','}) {
    const auto h = std::count(header.begin(), header.end(), d);
    const auto r = std::count(first_row.begin(), first_row.end(), d);
    if (h > 0 && h == r) return d;
  }
  // A header with trailing delimiters or a single column: take the most frequent candidate.
  char best = ',';
  std::ptrdiff_t best_count = 0;
  for (char d : {'\t', ';', ','}) {
    const auto h = std::count(header.begin(), header.end(), d);
    if (h > best_count) {
      best = d;
      best_count = h;
    }
  }
  return best;
}

}  // namespace

CsvColumn ParseHeaderCell(std::string_view cell) {
  CsvColumn col;
  cell = Trim(cell);
  col.header = std::string(cell);
  // "name (unit)" or "name [unit]"
  for (auto [open, close] : {std::pair{'(', ')'}, std::pair{'[', ']'}}) {
    if (!cell.empty() && cell.back() == close) {
      const std::size_t pos = cell.rfind(open);
      if (pos != std::string_view::npos && pos > 0) {
        col.name = std::string(Trim(cell.substr(0, pos)));
        col.unit = std::string(Trim(cell.substr(pos + 1, cell.size() - pos - 2)));
        return col;
      }
    }
  }
  // "strain_rate_per_s" -> unit "1/s"
  constexpr std::string_view kPerSecond = "_per_s";
  if (cell.size() > kPerSecond.size() && cell.ends_with(kPerSecond)) {
    col.name = std::string(cell.substr(0, cell.size() - kPerSecond.size()));
    col.unit = "1/s";
    return col;
  }
  const std::size_t us = cell.rfind('_');
  if (us != std::string_view::npos && us > 0) {
    const std::string_view suffix = cell.substr(us + 1);
    if (std::find(kKnownUnits.begin(), kKnownUnits.end(), suffix) != kKnownUnits.end()) {
      col.name = std::string(cell.substr(0, us));
      col.unit = std::string(suffix);
      return col;
    }
  }
  col.name = col.header;
  return col;
}

namespace {

using Lines = std::vector<std::pair<int, std::string_view>>;

// The non-comment, non-blank lines with their line numbers.
Lines DataLines(std::string_view text, char comment) {
  Lines lines;
  lines.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
  int line_no = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_no;
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view trimmed = Trim(line);
    if (!trimmed.empty() && trimmed.front() != comment) lines.emplace_back(line_no, line);
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

// The columns named by the header cells (at file line `line`), or col1, col2, ... without one.
std::vector<CsvColumn> HeaderColumns(const std::vector<std::string_view>& cells, int line,
                                     bool has_header, const std::string& source,
                                     ErrorList& errors) {
  std::vector<CsvColumn> columns;
  if (!has_header) {
    for (std::size_t c = 0; c < cells.size(); ++c)
      columns.push_back(CsvColumn{fmt::format("col{}", c + 1), fmt::format("col{}", c + 1), ""});
    return columns;
  }
  std::string scratch;
  double unused = 0.0;
  bool all_numeric = true;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    all_numeric = all_numeric && ParseNumber(cells[c], false, scratch, unused);
    columns.push_back(ParseHeaderCell(cells[c]));
    if (columns.back().header.empty()) {
      errors.Add(Location{source, line, static_cast<int>(c + 1), {}}, "empty header cell",
                 "a column name");
    }
  }
  if (all_numeric) {
    throw InputError(Error{Location{source, line, 0, {}},
                           "the first row holds numbers, not column names",
                           "a header row such as 'time_s,incident,transmitted'"});
  }
  return columns;
}

// The data rows read into columns, each bad cell reported (up to options.max_reported_errors).
class RowReader {
 public:
  RowReader(const CsvReadOptions& options, const std::string& source,
            const std::vector<CsvColumn>& columns, char delimiter, bool decimal_comma,
            ErrorList& errors)
      : options_(options),
        source_(source),
        columns_(columns),
        delimiter_(delimiter),
        decimal_comma_(decimal_comma),
        errors_(errors) {}

  void Read(const Lines& lines, std::size_t first, std::vector<std::vector<double>>& values,
            std::vector<int>& line_numbers) {
    const std::size_t ncols = columns_.size(), nrows = lines.size() - first;
    values.assign(ncols, std::vector<double>());
    for (auto& v : values) v.reserve(nrows);
    line_numbers.reserve(nrows);
    for (std::size_t r = first; r < lines.size(); ++r) {
      const int ln = lines[r].first;
      Split(lines[r].second, delimiter_, cells_);
      while (cells_.size() > ncols && cells_.back().empty()) cells_.pop_back();
      if (cells_.size() != ncols) {
        Report(ln, 0, {}, fmt::format("row has {} cells", cells_.size()),
               fmt::format("{} cells, as the header has", ncols));
        continue;
      }
      for (std::size_t c = 0; c < ncols; ++c) Cell(ln, c, values[c]);
      line_numbers.push_back(ln);
    }
    if (bad_cells_ > options_.max_reported_errors) {
      errors_.Add(
          Location{source_, 0, 0, {}},
          fmt::format("{} more bad cells not listed", bad_cells_ - options_.max_reported_errors));
    }
  }

 private:
  // Cell c of the row at file line ln appended to its column, or reported.
  void Cell(int ln, std::size_t c, std::vector<double>& column) {
    double v = 0.0;
    const std::string_view cell = cells_[c];
    const bool parsed = ParseNumber(cell, decimal_comma_, scratch_, v);
    if (!parsed || !std::isfinite(v)) {
      const bool missing = cell.empty() || (parsed && std::isnan(v));
      if (!(options_.allow_nan && missing)) {
        Report(ln, static_cast<int>(c + 1), columns_[c].header,
               cell.empty() ? std::string("empty cell") : fmt::format("'{}'", cell),
               parsed ? "a finite number" : "a number");
        return;
      }
      v = std::numeric_limits<double>::quiet_NaN();
    }
    column.push_back(v);
  }

  void Report(int line, int column, std::string key, std::string what, std::string expected) {
    ++bad_cells_;
    if (bad_cells_ <= options_.max_reported_errors) {
      errors_.Add(Location{source_, line, column, std::move(key)}, std::move(what),
                  std::move(expected));
    }
  }

  const CsvReadOptions& options_;
  const std::string& source_;
  const std::vector<CsvColumn>& columns_;
  char delimiter_;
  bool decimal_comma_;
  ErrorList& errors_;
  std::size_t bad_cells_ = 0;
  std::vector<std::string_view> cells_;
  std::string scratch_;
};

}  // namespace

CsvTable ParseCsv(std::string_view text, std::string source_name, const CsvReadOptions& options) {
  CsvTable table;
  table.source_ = std::move(source_name);
  ErrorList errors;
  const Lines lines = DataLines(text, options.comment);
  if (lines.empty()) {
    throw InputError(Error{Location{table.source_, 0, 0, {}}, "the file holds no data",
                           "a header row and at least one row of numbers"});
  }
  const std::size_t first_data = options.has_header ? 1 : 0;
  const std::string_view probe_row =
      lines.size() > first_data ? lines[first_data].second : lines[0].second;
  table.delimiter_ = options.delimiter.value_or(DetectDelimiter(lines[0].second, probe_row));
  std::vector<std::string_view> cells;
  Split(lines[0].second, table.delimiter_, cells);
  while (cells.size() > 1 && cells.back().empty()) cells.pop_back();
  table.columns_ = HeaderColumns(cells, lines[0].first, options.has_header, table.source_, errors);
  if (table.delimiter_ != ',' && lines.size() > first_data) {
    const std::string_view row = lines[first_data].second;
    table.decimal_comma_ =
        row.find(',') != std::string_view::npos && row.find('.') == std::string_view::npos;
  }
  RowReader(options, table.source_, table.columns_, table.delimiter_, table.decimal_comma_, errors)
      .Read(lines, first_data, table.values_, table.lines_);
  errors.ThrowIfAny();
  if (table.lines_.empty()) {
    throw InputError(Error{Location{table.source_, lines[0].first, 0, {}},
                           "the file has a header but no data rows",
                           "at least one row of numbers"});
  }
  return table;
}

CsvTable ReadCsv(const std::filesystem::path& path, const CsvReadOptions& options) {
  const MappedInput file(path, "CSV file");
  return ParseCsv(file.text(), path.string(), options);
}

std::optional<std::size_t> CsvTable::Find(std::string_view name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c].header == name) return c;
  }
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c].name == name) return c;
  }
  // "force_N" names the column headed "force (N)" or "force [N]"; "time_s" the one of "time [s]".
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const CsvColumn& col = columns_[c];
    if (col.unit.empty() || col.header == col.name) continue;
    const std::string unit = col.unit == "1/s" ? "per_s" : col.unit;
    if (col.name + "_" + unit == name) return c;
  }
  return std::nullopt;
}

std::size_t CsvTable::Require(std::string_view name) const {
  if (auto c = Find(name)) return *c;
  std::vector<std::string> headers;
  for (const auto& c : columns_) headers.push_back(c.header);
  std::string expected = "one of the columns " + QuotedList(headers);
  if (auto near = ClosestName(name, headers)) expected += "; did you mean '" + *near + "'?";
  throw InputError(
      Error{Location{source_, 0, 0, {}}, fmt::format("no column '{}'", name), expected});
}

const std::vector<double>& CsvTable::Column(std::string_view name) const {
  return values_[Require(name)];
}

std::vector<double> CsvTable::TakeColumn(std::string_view name) {
  std::vector<double> out = std::move(values_[Require(name)]);
  return out;
}

const CsvColumn& CsvTable::Info(std::string_view name) const { return columns_[Require(name)]; }

void WriteCsv(const std::filesystem::path& path, std::span<const CsvOutColumn> columns) {
  ROCKLAB_CHECK(!columns.empty(), "WriteCsv needs at least one column");
  const std::size_t rows = columns[0].size();
  std::string out;
  out.reserve((rows + 1) * columns.size() * 16);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    ROCKLAB_CHECK(columns[c].size() == rows,
                  fmt::format("column '{}' has {} values, the first has {}", columns[c].header,
                              columns[c].size(), rows));
    if (c > 0) out += ',';
    out += columns[c].header;
  }
  out += '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) out += ',';
      if (columns[c].text.empty()) {
        fmt::format_to(std::back_inserter(out), "{}", columns[c].values[r]);
      } else {
        out += columns[c].text[r];
      }
    }
    out += '\n';
  }
  WriteFileAtomic(path, out);
}

}  // namespace rocklab::core
