// Reading tidy CSV files (RFC 4180: quoted fields, doubled quotes, CRLF or LF, a header row).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "study/data/decimal_parse.h"
#include "volume/base/result.h"

namespace dc::study {

// Cells live in one buffer; a table of 10^6 rows costs a few bytes per cell beyond its text.
// One `--where COL=VALUE`: keep the rows whose cell in COL is VALUE (exact text).
struct RowFilter {
  std::string column, value;
};
// "COL=VALUE" (the first '=' splits; VALUE may be empty); a missing '=' or an empty column
// name is a usage error quoting the text.
[[nodiscard]] Result<RowFilter> parseRowFilter(std::string_view text);

class CsvTable {
 public:
  [[nodiscard]] const std::vector<std::string>& header() const { return header_; }
  [[nodiscard]] std::size_t rows() const { return lines_.size(); }
  [[nodiscard]] std::size_t columns() const { return header_.size(); }
  [[nodiscard]] std::string_view cell(std::size_t row, std::size_t column) const;
  // 1-based line of the file where a data row starts (for error messages).
  [[nodiscard]] int line(std::size_t row) const { return lines_[row]; }
  [[nodiscard]] const std::string& file() const { return file_; }
  // The column's index, or a bad-input error naming the file and the columns it has.
  [[nodiscard]] Result<std::size_t> column(std::string_view name) const;
  // Every cell of a column as an exact decimal; an empty or non-numeric cell is an error
  // naming file:line. Non-finite text (nan, inf) is rejected too unless allowNonFinite.
  [[nodiscard]] Result<std::vector<Decimal>> decimals(std::size_t column,
                                                      bool allowNonFinite = false) const;

  // The rows that pass every filter (filters on one column are alternatives, on different
  // columns all must hold), lines kept for messages. Errors: an unknown column, or no row
  // left (naming the filters).
  [[nodiscard]] Result<CsvTable> where(std::span<const RowFilter> filters) const;

  friend Result<CsvTable> parseCsv(std::string_view text, std::string_view fileName);

 private:
  [[nodiscard]] Result<void> parseRows(std::size_t column, bool allowNonFinite, std::size_t begin,
                                       std::size_t end, Decimal* out) const;
  std::string file_;
  std::vector<std::string> header_;
  std::string text_;                  // unescaped cell contents, back to back
  std::vector<std::uint64_t> start_;  // rows * columns + 1 offsets into text_
  std::vector<int> lines_;
};

// Parses CSV text; fileName is only used in error messages. Blank lines are skipped; every
// row must have as many fields as the header.
[[nodiscard]] Result<CsvTable> parseCsv(std::string_view text, std::string_view fileName);
[[nodiscard]] Result<CsvTable> readCsv(const std::string& path);

// Writing CSV fields: csvField in trial_csv.h.

}  // namespace dc::study
