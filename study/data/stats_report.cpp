#include "study/data/stats_report.h"

#include <algorithm>
#include <cmath>

#include "volume/base/format.h"

namespace dc::study {
namespace {

nlohmann::json pJson(const PValue& p) {
  return jsonNumber(p.p);
}
nlohmann::json boundJson(const PValue& p) {
  return p.belowFloor() ? nlohmann::json(p.bound) : nlohmann::json(nullptr);
}

nlohmann::json pairsJson(const std::vector<PairComparison>& pairs,
                         const std::vector<std::string>& names, const char* statistic) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : pairs)
    out.push_back({{"a", names[c.a]},
                   {"b", names[c.b]},
                   {"diff", jsonNumber(c.diff)},
                   {statistic, jsonNumber(c.statistic)},
                   {"df", jsonNumber(c.df)},
                   {"p", pJson(c.p)},
                   {"p_bound", boundJson(c.p)},
                   {"p_adjusted", pJson(c.pAdjusted)},
                   {"p_adjusted_bound", boundJson(c.pAdjusted)},
                   {"ci_low", jsonNumber(c.ciLow)},
                   {"ci_high", jsonNumber(c.ciHigh)}});
  return out;
}

std::string pairsText(const std::vector<PairComparison>& pairs,
                      const std::vector<std::string>& names, const char* statistic, bool adjusted) {
  std::string s;
  for (const auto& c : pairs)
    s += strf("  %s - %s: diff = %.6g, %s = %.6g, %s%s, 95%% CI [%.6g, %.6g]\n", names[c.a].c_str(),
              names[c.b].c_str(), c.diff, statistic, c.statistic,
              formatP(adjusted ? c.pAdjusted : c.p).c_str(), adjusted ? " (adjusted)" : "", c.ciLow,
              c.ciHigh);
  return s;
}

void addRepeated(nlohmann::json& j, const AnovaReport& r) {
  const RepeatedMeasures& rm = *r.repeated;
  j["subjects"] = rm.subjects;
  j["rm_F"] = jsonNumber(rm.f);
  j["rm_df_conditions"] = rm.dfConditions;
  j["rm_df_error"] = rm.dfError;
  j["rm_p"] = pJson(rm.p);
  j["rm_p_bound"] = boundJson(rm.p);
  j["ss_subjects"] = jsonNumber(rm.ssSubjects);
  j["ss_error"] = jsonNumber(rm.ssError);
  j["partial_eta_squared"] = jsonNumber(rm.partialEtaSquared);
  j["generalized_eta_squared"] = jsonNumber(rm.generalizedEtaSquared);
  j["sphericity_applicable"] = rm.conditions > 2;
  j["mauchly_w"] = jsonNumber(rm.mauchlyW);
  j["mauchly_chi2"] = jsonNumber(rm.mauchlyChi2);
  j["mauchly_df"] = jsonNumber(rm.mauchlyDf);
  j["mauchly_p"] = pJson(rm.mauchlyP);
  j["epsilon_gg"] = jsonNumber(rm.epsilonGG);
  j["p_gg"] = pJson(rm.pGG);
  j["p_gg_bound"] = boundJson(rm.pGG);
  j["epsilon_hf"] = jsonNumber(rm.epsilonHF);
  j["p_hf"] = pJson(rm.pHF);
  j["p_hf_bound"] = boundJson(rm.pHF);
  j["epsilon_lower_bound"] = rm.epsilonLowerBound;
  j["rm_note"] = rm.note;
  j["replicated_cells_averaged"] = r.subjects ? r.subjects->replicatedCells : 0;
  j["paired_holm"] = pairsJson(r.pairedHolm, r.groupNames, "t");
  j["paired_bonferroni"] = pairsJson(r.pairedBonferroni, r.groupNames, "t");
}

// The matrix's columns in the order of the groups, so names, statistics and pairs agree.
Result<SubjectMatrix> alignConditions(const SubjectMatrix& m,
                                      const std::vector<std::string>& names) {
  if (m.conditions.size() != names.size())
    return makeError(ErrorCode::kBadInput, "subjects and groups name different conditions");
  SubjectMatrix out = m;
  out.conditions = names;
  for (std::size_t s = 0; s < m.cells.size(); ++s)
    for (std::size_t c = 0; c < names.size(); ++c) {
      auto it = std::find(m.conditions.begin(), m.conditions.end(), names[c]);
      if (it == m.conditions.end())
        return makeError(ErrorCode::kBadInput, "group '" + names[c] + "' has no subjects");
      out.cells[s][c] = m.cells[s][static_cast<std::size_t>(it - m.conditions.begin())];
    }
  return out;
}

}  // namespace

nlohmann::json jsonNumber(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return nullptr;
  return v > 0.0 ? "inf" : "-inf";
}

std::string dumpJson(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string formatP(const PValue& p) {
  if (p.belowFloor()) return strf("p < %.3g", p.bound);
  if (std::isnan(p.p)) return "p = NaN";
  return strf("p = %.6g", p.p);
}

Result<AnovaReport> analyseGroups(const Groups& groups, double offset,
                                  const SubjectMatrix* subjects) {
  AnovaReport r;
  r.groupNames = groups.names;
  for (const auto& g : groups.values) {
    auto d = describe(g, offset);
    if (!d) return std::unexpected(d.error());
    r.groupStats.push_back(*d);
  }
  auto one = oneWayAnova(groups.values);
  if (!one) return std::unexpected(one.error());
  r.oneWay = *one;
  if (auto w = welchAnova(groups.values))
    r.welch = *w;
  else
    r.welchSkipped = w.error().message;
  if (auto t = tukeyHsd(groups.values))
    r.tukey = *t;
  else
    r.tukeySkipped = t.error().message;
  if (subjects) {
    auto ordered = alignConditions(*subjects, groups.names);
    if (!ordered) return std::unexpected(ordered.error());
    auto rm = repeatedMeasuresAnova(ordered->cells, ordered->exactlyAdditive);
    if (!rm) return std::unexpected(rm.error());
    if (auto h = pairedTTests(ordered->cells, Adjustment::kHolm)) r.pairedHolm = *h;
    if (auto b = pairedTTests(ordered->cells, Adjustment::kBonferroni)) r.pairedBonferroni = *b;
    r.subjects = std::move(*ordered);
    r.repeated = *rm;
  }
  return r;
}

nlohmann::json toJson(const AnovaReport& r) {
  const OneWayAnova& a = r.oneWay;
  nlohmann::json j = {{"F", jsonNumber(a.f)},
                      {"df_between", a.dfBetween},
                      {"df_within", a.dfWithin},
                      {"p", pJson(a.p)},
                      {"p_bound", boundJson(a.p)},
                      {"ss_between", jsonNumber(a.ssBetween)},
                      {"ss_within", jsonNumber(a.ssWithin)},
                      {"ms_between", jsonNumber(a.msBetween)},
                      {"ms_within", jsonNumber(a.msWithin)},
                      {"eta_squared", jsonNumber(a.etaSquared)},
                      {"omega_squared", jsonNumber(a.omegaSquared)},
                      {"n", a.n},
                      {"note", a.note}};
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < r.groupStats.size(); ++g) {
    const Descriptive& d = r.groupStats[g];
    groups.push_back({{"name", r.groupNames[g]},
                      {"n", d.n},
                      {"mean", d.mean},
                      {"sd", jsonNumber(d.sd)},
                      {"median", d.median}});
  }
  j["groups"] = groups;
  if (r.welch)
    j["welch"] = {{"F", jsonNumber(r.welch->f)},
                  {"df1", r.welch->df1},
                  {"df2", jsonNumber(r.welch->df2)},
                  {"p", pJson(r.welch->p)},
                  {"p_bound", boundJson(r.welch->p)}};
  else
    j["welch"] = {{"skipped", r.welchSkipped}};
  j["tukey"] = pairsJson(r.tukey, r.groupNames, "q");
  if (!r.tukeySkipped.empty()) j["tukey_skipped"] = r.tukeySkipped;
  if (r.repeated) addRepeated(j, r);
  return j;
}

std::string toText(const AnovaReport& r) {
  const OneWayAnova& a = r.oneWay;
  std::string s =
      strf("one-way ANOVA: F(%g, %g) = %.6g, %s, eta^2 = %.4g, omega^2 = %.4g\n", a.dfBetween,
           a.dfWithin, a.f, formatP(a.p).c_str(), a.etaSquared, a.omegaSquared);
  s += strf("  SS_between = %.10g, SS_within = %.10g, MS_between = %.10g, MS_within = %.10g\n",
            a.ssBetween, a.ssWithin, a.msBetween, a.msWithin);
  if (!a.note.empty()) s += "  note: " + a.note + "\n";
  for (std::size_t g = 0; g < r.groupStats.size(); ++g)
    s += strf("  %s: n = %zu, mean = %.10g, sd = %.6g\n", r.groupNames[g].c_str(),
              r.groupStats[g].n, r.groupStats[g].mean, r.groupStats[g].sd);
  if (r.welch)
    s += strf("Welch ANOVA: F(%g, %.4g) = %.6g, %s\n", r.welch->df1, r.welch->df2, r.welch->f,
              formatP(r.welch->p).c_str());
  else
    s += "Welch ANOVA: skipped (" + r.welchSkipped + ")\n";
  if (r.tukeySkipped.empty())
    s += "Tukey HSD:\n" + pairsText(r.tukey, r.groupNames, "q", false);
  else
    s += "Tukey HSD: skipped (" + r.tukeySkipped + ")\n";
  if (r.repeated) {
    const RepeatedMeasures& rm = *r.repeated;
    s += strf("repeated-measures ANOVA (%zu subjects): F(%g, %g) = %.6g, %s\n", rm.subjects,
              rm.dfConditions, rm.dfError, rm.f, formatP(rm.p).c_str());
    s += strf("  partial eta^2 = %.4g, generalized eta^2 = %.4g\n", rm.partialEtaSquared,
              rm.generalizedEtaSquared);
    if (rm.conditions == 2) {
      s += "  sphericity: not applicable (two conditions); no correction needed\n";
    } else {
      if (std::isnan(rm.mauchlyChi2))
        s += strf("  Mauchly W = %.6g (test not available)\n", rm.mauchlyW);
      else
        s += strf("  Mauchly W = %.6g, chi^2(%g) = %.6g, %s\n", rm.mauchlyW, rm.mauchlyDf,
                  rm.mauchlyChi2, formatP(rm.mauchlyP).c_str());
      s += strf("  Greenhouse-Geisser epsilon = %.6g, %s; Huynh-Feldt epsilon = %.6g, %s\n",
                rm.epsilonGG, formatP(rm.pGG).c_str(), rm.epsilonHF, formatP(rm.pHF).c_str());
    }
    if (!rm.note.empty()) s += "  note: " + rm.note + "\n";
    s += "paired t-tests (Holm):\n" + pairsText(r.pairedHolm, r.groupNames, "t", true);
    s += "paired t-tests (Bonferroni):\n" + pairsText(r.pairedBonferroni, r.groupNames, "t", true);
  }
  return s;
}

nlohmann::json toJson(const Pearson& p) {
  return {{"r", p.r},
          {"n", p.n},
          {"t", jsonNumber(p.t)},
          {"df", p.df},
          {"p", pJson(p.p)},
          {"p_bound", boundJson(p.p)},
          {"ci_low", jsonNumber(p.ciLow)},
          {"ci_high", jsonNumber(p.ciHigh)},
          {"ci_level", p.ciLevel},
          {"significant", p.significant()}};
}

std::string toText(const Pearson& p) {
  return strf("Pearson r = %.6g (n = %zu), t(%g) = %.6g, %s, %g%% CI [%.6g, %.6g]%s\n", p.r, p.n,
              p.df, p.t, formatP(p.p).c_str(), 100.0 * p.ciLevel, p.ciLow, p.ciHigh,
              p.significant() ? ", significant at .05" : "");
}

}  // namespace dc::study
