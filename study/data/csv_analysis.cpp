#include "study/data/csv_analysis.h"

namespace dc::study {
namespace {

// A statistics error about a whole file: name the file, keep the message.
Error inFile(const CsvTable& t, Error e) {
  if (e.file.empty()) e.file = t.file();
  return e;
}

std::vector<std::string_view> labels(const CsvTable& t, std::size_t column) {
  std::vector<std::string_view> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) out[r] = t.cell(r, column);
  return out;
}

}  // namespace

Result<GroupedColumn> groupedColumn(const CsvTable& table, std::string_view group,
                                    std::string_view value,
                                    std::optional<std::string_view> subject) {
  auto gc = table.column(group);
  if (!gc) return std::unexpected(gc.error());
  auto vc = table.column(value);
  if (!vc) return std::unexpected(vc.error());
  if (table.rows() == 0) return badInput(table.file(), "no data rows");
  auto decimals = table.decimals(*vc);
  if (!decimals) return std::unexpected(decimals.error());
  ShiftedValues shifted = shiftDecimals(*decimals);
  GroupedColumn out;
  out.offset = shifted.offset;
  out.offsetText = shifted.offsetText;
  const auto groupLabels = labels(table, *gc);
  out.groups = groupBy(groupLabels, shifted.values);
  if (subject) {
    auto sc = table.column(*subject);
    if (!sc) return std::unexpected(sc.error());
    auto m = subjectMatrix(labels(table, *sc), groupLabels, shifted.values);
    if (!m) return std::unexpected(inFile(table, m.error()));
    out.subjects = std::move(*m);
  }
  return out;
}

Result<PairedColumns> pairedColumns(const CsvTable& table, std::string_view x, std::string_view y) {
  auto xc = table.column(x);
  if (!xc) return std::unexpected(xc.error());
  auto yc = table.column(y);
  if (!yc) return std::unexpected(yc.error());
  auto xd = table.decimals(*xc);
  if (!xd) return std::unexpected(xd.error());
  auto yd = table.decimals(*yc);
  if (!yd) return std::unexpected(yd.error());
  return PairedColumns{shiftDecimals(*xd).values, shiftDecimals(*yd).values};
}

Result<AnovaReport> anovaFromCsv(const CsvTable& table, std::string_view group,
                                 std::string_view value, std::optional<std::string_view> subject) {
  auto g = groupedColumn(table, group, value, subject);
  if (!g) return std::unexpected(g.error());
  auto r = analyseGroups(g->groups, g->offset, g->subjects ? &*g->subjects : nullptr);
  if (!r) return std::unexpected(inFile(table, r.error()));
  return r;
}

Result<Pearson> pearsonFromCsv(const CsvTable& table, std::string_view x, std::string_view y) {
  auto c = pairedColumns(table, x, y);
  if (!c) return std::unexpected(c.error());
  auto p = pearson(c->x, c->y);
  if (!p) return std::unexpected(inFile(table, p.error()));
  return p;
}

}  // namespace dc::study
