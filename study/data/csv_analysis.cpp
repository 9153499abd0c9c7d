#include "study/data/csv_analysis.h"

#include <algorithm>
#include <unordered_map>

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

// a + b and a * b in 128 bits, false on overflow.
bool addTo(Int128& a, Int128 b) {
  return !__builtin_add_overflow(a, b, &a);
}
bool subFrom(Int128& a, Int128 b) {
  return !__builtin_sub_overflow(a, b, &a);
}
bool mulBy(Int128& a, Int128 b) {
  return !__builtin_mul_overflow(a, b, &a);
}

// Whether the subject x condition cell means of the exact decimals are additive, i.e. every
// residual m_ij - m_i. - m_.j + m.. is zero; equivalently m_ij - m_i0 - m_0j + m_00 = 0 for
// all i, j. Decided in integers (sums S at a common power of ten, counts r, cross-multiplied);
// false when a number does not fit 128 bits (then the rounded computation stands).
bool exactlyAdditive(std::span<const Decimal> decimals, std::span<const std::string_view> subjects,
                     std::span<const std::string_view> conditions, const SubjectMatrix& m) {
  const std::size_t ns = m.subjects.size(), nc = m.conditions.size();
  std::unordered_map<std::string_view, std::size_t> si, ci;
  for (std::size_t i = 0; i < ns; ++i) si.emplace(m.subjects[i], i);
  for (std::size_t c = 0; c < nc; ++c) ci.emplace(m.conditions[c], c);
  int common = 0;
  for (const Decimal& d : decimals) common = std::min(common, d.exponent);
  std::vector<Int128> sum(ns * nc, 0), count(ns * nc, 0);
  for (std::size_t r = 0; r < decimals.size(); ++r) {
    Int128 v = decimals[r].mantissa;
    for (int e = decimals[r].exponent; v != 0 && e > common; --e)
      if (!mulBy(v, 10)) return false;
    const std::size_t k = si.at(subjects[r]) * nc + ci.at(conditions[r]);
    if (!addTo(sum[k], v)) return false;
    ++count[k];
  }
  auto at = [&](std::size_t i, std::size_t j) { return i * nc + j; };
  for (std::size_t i = 1; i < ns; ++i)
    for (std::size_t j = 1; j < nc; ++j) {
      const std::size_t a = at(i, j), b = at(i, 0), c = at(0, j), d = at(0, 0);
      // S_a/r_a - S_b/r_b - S_c/r_c + S_d/r_d, times r_a r_b r_c r_d.
      Int128 t1 = sum[a], t2 = sum[b], t3 = sum[c], t4 = sum[d];
      if (!mulBy(t1, count[b]) || !mulBy(t1, count[c]) || !mulBy(t1, count[d]) ||
          !mulBy(t2, count[a]) || !mulBy(t2, count[c]) || !mulBy(t2, count[d]) ||
          !mulBy(t3, count[a]) || !mulBy(t3, count[b]) || !mulBy(t3, count[d]) ||
          !mulBy(t4, count[a]) || !mulBy(t4, count[b]) || !mulBy(t4, count[c]))
        return false;
      Int128 total = t1;
      if (!subFrom(total, t2) || !subFrom(total, t3) || !addTo(total, t4)) return false;
      if (total != 0) return false;
    }
  return true;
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
    const auto subjectLabels = labels(table, *sc);
    auto m = subjectMatrix(subjectLabels, groupLabels, shifted.values);
    if (!m) return std::unexpected(inFile(table, m.error()));
    m->exactlyAdditive = exactlyAdditive(*decimals, subjectLabels, groupLabels, *m);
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
