#include "study/data/csv.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "volume/base/format.h"
#include "volume/base/input_file.h"
#include "volume/base/parallel_for.h"

namespace dc::study {
namespace {

// A table larger than this is not a study's export; read it in parts.
constexpr std::uint64_t kMaxCsvBytes = std::uint64_t{1} << 30;

// One pass over the text: fields of one record, the record's first line, quotes handled.
class Scanner {
 public:
  Scanner(std::string_view text, std::string_view file) : s_(text), file_(file) {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte-order mark
  }
  [[nodiscard]] bool done() const { return pos_ >= s_.size(); }
  [[nodiscard]] int line() const { return line_; }

  // Appends the next record's fields to out (contents) and ends (offsets); returns false at
  // a blank line (nothing appended).
  Result<bool> record(std::string& out, std::vector<std::uint64_t>& ends) {
    if (s_[pos_] == '\n' || s_.substr(pos_, 2) == "\r\n") {
      pos_ += s_[pos_] == '\n' ? 1 : 2;
      ++line_;
      return false;
    }
    for (;;) {
      auto field = this->field(out);
      if (!field) return std::unexpected(field.error());
      ends.push_back(out.size());
      if (pos_ >= s_.size()) return true;
      const char c = s_[pos_];
      if (c == ',') {
        ++pos_;
        continue;
      }
      pos_ += (c == '\r' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '\n') ? 2 : 1;
      ++line_;
      return true;
    }
  }

 private:
  Result<void> field(std::string& out) {
    if (pos_ < s_.size() && s_[pos_] == '"') {
      const int startLine = line_;
      ++pos_;
      for (;;) {
        if (pos_ >= s_.size()) return badInput(file_, "quoted field is never closed", startLine);
        const char c = s_[pos_++];
        if (c == '"') {
          if (pos_ < s_.size() && s_[pos_] == '"') {
            out.push_back('"');
            ++pos_;
            continue;
          }
          break;
        }
        if (c == '\n') ++line_;
        out.push_back(c);
      }
      if (pos_ < s_.size() && s_[pos_] != ',' && s_[pos_] != '\n' && s_[pos_] != '\r')
        return badInput(file_, "text after a closing quote", line_);
      return {};
    }
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == ',' || c == '\n' || (c == '\r' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '\n'))
        break;
      if (c == '"') return badInput(file_, "quote inside an unquoted field", line_);
      out.push_back(c);
      ++pos_;
    }
    return {};
  }

  std::string_view s_;
  std::string_view file_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

std::string trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return std::string(s);
}

}  // namespace

std::string_view CsvTable::cell(std::size_t row, std::size_t column) const {
  const std::size_t k = row * header_.size() + column;
  return std::string_view(text_).substr(start_[k], start_[k + 1] - start_[k]);
}

Result<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  std::string have;
  for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
  return badInput(file_,
                  strf("no column '%.*s' (columns: %s)", static_cast<int>(name.size()), name.data(),
                       have.c_str()),
                  1);
}

Result<RowFilter> parseRowFilter(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return badUsage(
        strf("--where '%.*s': expected COLUMN=VALUE", static_cast<int>(text.size()), text.data()));
  return RowFilter{std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

Result<CsvTable> CsvTable::where(std::span<const RowFilter> filters) const {
  if (filters.empty()) return *this;
  // Group the filters by column: one column's values are alternatives.
  std::vector<std::pair<std::size_t, std::vector<std::string_view>>> byColumn;
  for (const RowFilter& f : filters) {
    auto c = column(f.column);
    if (!c) return std::unexpected(c.error());
    auto it = std::find_if(byColumn.begin(), byColumn.end(),
                           [&](const auto& e) { return e.first == *c; });
    if (it == byColumn.end()) it = byColumn.insert(byColumn.end(), {*c, {}});
    it->second.push_back(f.value);
  }
  CsvTable out;
  out.file_ = file_;
  out.header_ = header_;
  out.start_.push_back(0);
  for (std::size_t r = 0; r < rows(); ++r) {
    const bool keep = std::all_of(byColumn.begin(), byColumn.end(), [&](const auto& e) {
      return std::find(e.second.begin(), e.second.end(), cell(r, e.first)) != e.second.end();
    });
    if (!keep) continue;
    for (std::size_t c = 0; c < columns(); ++c) {
      out.text_ += cell(r, c);
      out.start_.push_back(out.text_.size());
    }
    out.lines_.push_back(lines_[r]);
  }
  if (out.rows() == 0) {
    std::string what;
    for (const RowFilter& f : filters)
      what += (what.empty() ? "" : ", ") + f.column + "=" + f.value;
    return badInput(file_, "no rows match --where " + what);
  }
  return out;
}

Result<void> CsvTable::parseRows(std::size_t column, bool allowNonFinite, std::size_t begin,
                                 std::size_t end, Decimal* out) const {
  for (std::size_t r = begin; r < end; ++r) {
    const std::string_view text = cell(r, column);
    auto d = parseDecimal(text);
    // Finite text beyond the double range (1e400) would become inf further on, far from here.
    const bool outOfRange = d && d->kind == Decimal::Kind::kFinite && !std::isfinite(d->approx);
    if (d && !outOfRange && (allowNonFinite || d->kind == Decimal::Kind::kFinite)) {
      out[r] = *d;
      continue;
    }
    const std::string shown(text.substr(0, 40));
    const char* what = outOfRange ? "value '%s' is beyond the range of a double (+-1.8e308)"
                       : d        ? "value '%s' is not finite"
                                  : "'%s' is not a number";
    return badInput(
        file_, strf("column '%s': ", header_[column].c_str()) + strf(what, shown.c_str()), line(r));
  }
  return {};
}

Result<std::vector<Decimal>> CsvTable::decimals(std::size_t column, bool allowNonFinite) const {
  std::vector<Decimal> out(rows());
  // Large columns parse in parallel chunks; the first bad row (in file order) is reported:
  // each chunk stops at its first bad row and the first failing chunk wins.
  constexpr std::int64_t kRowsPerChunk = 65536;
  const auto count = static_cast<std::int64_t>(rows());
  std::vector<Result<void>> results(
      static_cast<std::size_t>((count + kRowsPerChunk - 1) / kRowsPerChunk));
  parallelFor(count, std::min(resolveThreads(0), 8), kRowsPerChunk,
              [&](std::int64_t begin, std::int64_t end) {
                results[static_cast<std::size_t>(begin / kRowsPerChunk)] =
                    parseRows(column, allowNonFinite, static_cast<std::size_t>(begin),
                              static_cast<std::size_t>(end), out.data());
              });
  for (auto& r : results)
    if (!r) return std::unexpected(r.error());
  return out;
}

Result<CsvTable> parseCsv(std::string_view text, std::string_view fileName) {
  CsvTable t;
  t.file_ = std::string(fileName);
  Scanner scan(text, fileName);
  std::string headerText;
  std::vector<std::uint64_t> headerEnds;
  while (!scan.done() && headerEnds.empty()) {
    auto got = scan.record(headerText, headerEnds);
    if (!got) return std::unexpected(got.error());
  }
  if (headerEnds.empty()) return badInput(fileName, "empty file: no header row");
  std::uint64_t begin = 0;
  for (auto end : headerEnds) {
    t.header_.push_back(trimmed(std::string_view(headerText).substr(begin, end - begin)));
    begin = end;
  }
  const std::size_t columns = t.header_.size();
  t.start_.push_back(0);
  while (!scan.done()) {
    const int line = scan.line();
    const std::size_t before = t.start_.size();
    auto got = scan.record(t.text_, t.start_);
    if (!got) return std::unexpected(got.error());
    if (!*got) continue;
    const std::size_t fields = t.start_.size() - before;
    if (fields != columns)
      return badInput(fileName, strf("row has %zu fields but the header has %zu", fields, columns),
                      line);
    t.lines_.push_back(line);
  }
  return t;
}

Result<CsvTable> readCsv(const std::string& path) {
  auto text = readTextFile(path, kMaxCsvBytes);
  if (!text) return std::unexpected(text.error());
  return parseCsv(*text, path);
}

}  // namespace dc::study
