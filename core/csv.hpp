// Numeric CSV tables with units in the header, as oscilloscopes, load frames and rocklab write
// them.
//
// Reading: the first line that is not a comment is the header; each header cell is a column
// name with an optional unit, written `time_s`, `time (s)` or `time [s]` (a trailing `_unit`
// counts as a unit only for the SI and lab units that rocklab knows, so `strain` and
// `incident_bar` stay names). The delimiter (comma, semicolon or tab) is detected from the
// header and the first data row; semicolon files with decimal commas ("1,5e-3") are read too.
// Lines starting with the comment character are skipped anywhere. Every cell that is not a
// finite number is reported with its file line and column, all at once, in one InputError.
//
// Writing: WriteCsv puts `name_unit` headers and full round-trip precision, through an
// atomic write (a temporary file renamed when complete).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rocklab::core {

struct CsvColumn {
  std::string header;  // the header cell as written, e.g. "time_s"
  std::string name;    // the name without its unit, e.g. "time"
  std::string unit;    // "s"; empty for dimensionless or unknown
};

struct CsvReadOptions {
  std::optional<char> delimiter;  // detected when unset
  char comment = '#';             // lines starting with it are skipped
  bool has_header = true;         // false: columns are named col1, col2, ...
  bool allow_nan = false;         // true: "nan" and empty cells read as NaN instead of errors
  std::size_t max_reported_errors = 20;  // further bad cells are counted, not listed
};

class CsvTable {
 public:
  const std::string& source() const { return source_; }
  char delimiter() const { return delimiter_; }
  bool decimal_comma() const { return decimal_comma_; }
  std::size_t rows() const { return lines_.size(); }
  std::size_t cols() const { return columns_.size(); }
  const std::vector<CsvColumn>& columns() const { return columns_; }

  // Index of the column whose header or name is `name`; nullopt when there is none.
  std::optional<std::size_t> Find(std::string_view name) const;
  // The values of a column by header or name. A missing column is an InputError that lists the
  // columns there are and suggests the nearest.
  const std::vector<double>& Column(std::string_view name) const;
  // The column's values moved out of the table (a long record's columns are not copied); the
  // table's column is empty after.
  std::vector<double> TakeColumn(std::string_view name);
  const std::vector<double>& Column(std::size_t index) const { return values_.at(index); }
  const CsvColumn& Info(std::string_view name) const;
  // The file line (1-based) of data row `row`, for messages.
  int LineOfRow(std::size_t row) const { return lines_.at(row); }

 private:
  friend CsvTable ParseCsv(std::string_view, std::string, const CsvReadOptions&);
  std::size_t Require(std::string_view name) const;

  std::string source_;
  char delimiter_ = ',';
  bool decimal_comma_ = false;
  std::vector<CsvColumn> columns_;
  std::vector<std::vector<double>> values_;  // values_[column][row]
  std::vector<int> lines_;                   // file line of each data row
};

// Splits a header cell into name and unit ("stress_Pa" -> {"stress", "Pa"}).
CsvColumn ParseHeaderCell(std::string_view cell);

CsvTable ParseCsv(std::string_view text, std::string source_name,
                  const CsvReadOptions& options = {});
CsvTable ReadCsv(const std::filesystem::path& path, const CsvReadOptions& options = {});

// One column to write: header cell (with unit, e.g. "time_s") and its values.
// A column of numbers, or (`text` given, `values` empty) of names: a closed choice written as the
// name its enum has in the configs (EnumToString), never as a code.
struct CsvOutColumn {
  std::string header;
  std::span<const double> values;
  std::span<const std::string> text = {};

  std::size_t size() const { return text.empty() ? values.size() : text.size(); }
};

// Writes the columns (all of one length) to `path` atomically.
void WriteCsv(const std::filesystem::path& path, std::span<const CsvOutColumn> columns);

}  // namespace rocklab::core
