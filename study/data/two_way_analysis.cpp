#include "study/data/two_way_analysis.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "study/data/decimal_parse.h"
#include "study/data/grouping.h"
#include "study/data/stats_report.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

std::vector<std::string> levelsOf(const CsvTable& t, std::size_t column) {
  std::vector<std::string> out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string_view v = t.cell(r, column);
    if (std::find(out.begin(), out.end(), v) == out.end()) out.emplace_back(v);
  }
  return out;
}

nlohmann::json pValue(const PValue& p) {
  return jsonNumber(p.p);
}

std::string sphericityText(const WithinEffect& e) {
  const Sphericity& s = e.sphericity;
  if (!s.applicable) return "    sphericity: not applicable (two levels); no correction needed\n";
  std::string t;
  if (std::isnan(s.mauchlyChi2))
    t = strf("    Mauchly W = %.6g (test not available: %s)\n", s.mauchlyW,
             s.note.empty() ? "no error variation" : s.note.c_str());
  else
    t = strf("    Mauchly W = %.6g, chi^2(%g) = %.6g, %s\n", s.mauchlyW, s.mauchlyDf, s.mauchlyChi2,
             formatP(s.mauchlyP).c_str());
  return t + strf("    Greenhouse-Geisser epsilon = %.6g, %s; Huynh-Feldt epsilon = %.6g, %s\n",
                  s.epsilonGG, formatP(e.pGG).c_str(), s.epsilonHF, formatP(e.pHF).c_str());
}

}  // namespace

std::string effectName(const TwoWayReport& r, std::size_t effect) {
  return effect == 0   ? r.factors[0]
         : effect == 1 ? r.factors[1]
                       : r.factors[0] + " x " + r.factors[1];
}

Result<TwoWayReport> twoWayFromCsv(const CsvTable& table, std::string_view factorA,
                                   std::string_view factorB, std::string_view subject,
                                   std::string_view value) {
  if (factorA == factorB)
    return badUsage(strf("--within names '%.*s' twice: give two different columns",
                         static_cast<int>(factorA.size()), factorA.data()));
  auto ac = table.column(factorA);
  if (!ac) return std::unexpected(ac.error());
  auto bc = table.column(factorB);
  if (!bc) return std::unexpected(bc.error());
  auto sc = table.column(subject);
  if (!sc) return std::unexpected(sc.error());
  auto vc = table.column(value);
  if (!vc) return std::unexpected(vc.error());
  if (table.rows() == 0) return badInput(table.file(), "no data rows");
  auto decimals = table.decimals(*vc);
  if (!decimals) return std::unexpected(decimals.error());
  const ShiftedValues shifted = shiftDecimals(*decimals);  // every statistic is shift-invariant

  TwoWayReport r;
  r.factors = {std::string(factorA), std::string(factorB)};
  r.levels = {levelsOf(table, *ac), levelsOf(table, *bc)};
  const std::size_t la = r.levels[0].size(), lb = r.levels[1].size();
  for (std::size_t f = 0; f < 2; ++f)
    if (r.levels[f].size() < 2)
      return badInput(table.file(), "factor '" + r.factors[f] + "' has one level (" +
                                        r.levels[f][0] + "): a two-way design needs two");
  // One condition per cell, named as the error for a missing cell should read.
  std::vector<std::string> cellNames(la * lb);
  for (std::size_t a = 0; a < la; ++a)
    for (std::size_t b = 0; b < lb; ++b)
      cellNames[a * lb + b] =
          r.factors[0] + "=" + r.levels[0][a] + ", " + r.factors[1] + "=" + r.levels[1][b];
  std::vector<std::string_view> subjects(table.rows()), cells(table.rows());
  std::map<std::pair<std::string_view, std::string_view>, std::size_t> cellOf;
  for (std::size_t a = 0; a < la; ++a)
    for (std::size_t b = 0; b < lb; ++b) cellOf[{r.levels[0][a], r.levels[1][b]}] = a * lb + b;
  std::vector<bool> seen(la * lb, false);
  for (std::size_t row = 0; row < table.rows(); ++row) {
    subjects[row] = table.cell(row, *sc);
    const std::size_t k = cellOf.at({table.cell(row, *ac), table.cell(row, *bc)});
    cells[row] = cellNames[k];
    seen[k] = true;
  }
  for (std::size_t k = 0; k < seen.size(); ++k)
    if (!seen[k]) return badInput(table.file(), "no rows for " + cellNames[k]);
  auto m = subjectMatrix(subjects, cells, shifted.values);
  if (!m) {
    Error e = m.error();
    if (e.file.empty()) e.file = table.file();
    return std::unexpected(e);
  }
  // subjectMatrix orders conditions by first appearance; put them in cell order.
  std::vector<std::size_t> column(la * lb);
  for (std::size_t c = 0; c < m->conditions.size(); ++c)
    column[static_cast<std::size_t>(
        std::find(cellNames.begin(), cellNames.end(), m->conditions[c]) - cellNames.begin())] = c;
  std::vector<std::vector<double>> data(m->subjects.size(), std::vector<double>(la * lb));
  for (std::size_t i = 0; i < data.size(); ++i)
    for (std::size_t k = 0; k < la * lb; ++k) data[i][k] = m->cells[i][column[k]];
  r.subjects = m->subjects.size();
  r.replicatedCells = m->replicatedCells;
  auto anova = twoWayRepeatedMeasures(data, la, lb);
  if (!anova) {
    Error e = anova.error();
    e.file = table.file();
    return std::unexpected(e);
  }
  r.anova = *anova;
  return r;
}

nlohmann::json toJson(const TwoWayReport& r) {
  nlohmann::json effects = nlohmann::json::array();
  for (std::size_t k = 0; k < 3; ++k) {
    const WithinEffect& e = r.anova.effects[k];
    const Sphericity& s = e.sphericity;
    effects.push_back({{"effect", effectName(r, k)},
                       {"F", jsonNumber(e.f)},
                       {"df", e.df},
                       {"df_error", e.dfError},
                       {"p", pValue(e.p)},
                       {"p_bound", e.p.belowFloor() ? nlohmann::json(e.p.bound) : nullptr},
                       {"ss", jsonNumber(e.ss)},
                       {"ss_error", jsonNumber(e.ssError)},
                       {"partial_eta_squared", jsonNumber(e.partialEtaSquared)},
                       {"generalized_eta_squared", jsonNumber(e.generalizedEtaSquared)},
                       {"sphericity_applicable", s.applicable},
                       {"mauchly_w", jsonNumber(s.mauchlyW)},
                       {"mauchly_chi2", jsonNumber(s.mauchlyChi2)},
                       {"mauchly_df", jsonNumber(s.mauchlyDf)},
                       {"mauchly_p", pValue(s.mauchlyP)},
                       {"epsilon_gg", jsonNumber(s.epsilonGG)},
                       {"p_gg", pValue(e.pGG)},
                       {"epsilon_hf", jsonNumber(s.epsilonHF)},
                       {"p_hf", pValue(e.pHF)},
                       {"note", e.note}});
  }
  nlohmann::json factors = nlohmann::json::array();
  for (std::size_t f = 0; f < 2; ++f)
    factors.push_back({{"name", r.factors[f]}, {"levels", r.levels[f]}});
  return {{"design", "two-way repeated measures"},         {"subjects", r.subjects},
          {"replicated_cells", r.replicatedCells},         {"factors", factors},
          {"ss_subjects", jsonNumber(r.anova.ssSubjects)}, {"effects", effects}};
}

std::string toText(const TwoWayReport& r) {
  std::string s = strf(
      "two-way repeated-measures ANOVA (%zu subjects; %s: %zu levels, %s: %zu "
      "levels)\n",
      r.subjects, r.factors[0].c_str(), r.levels[0].size(), r.factors[1].c_str(),
      r.levels[1].size());
  if (r.replicatedCells > 0)
    s += strf("  %zu subject x cell means average more than one row\n", r.replicatedCells);
  for (std::size_t k = 0; k < 3; ++k) {
    const WithinEffect& e = r.anova.effects[k];
    s += strf("  %s: F(%g, %g) = %.6g, %s; partial eta^2 = %.4g, generalized eta^2 = %.4g\n",
              effectName(r, k).c_str(), e.df, e.dfError, e.f, formatP(e.p).c_str(),
              e.partialEtaSquared, e.generalizedEtaSquared);
    s += sphericityText(e);
    if (!e.note.empty()) s += "    note: " + e.note + "\n";
  }
  return s;
}

}  // namespace dc::study
