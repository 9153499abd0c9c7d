// One analysis of grouped data (the descriptive table, one-way and Welch ANOVA, Tukey HSD,
// and with subjects the repeated-measures ANOVA and corrected paired t-tests), and its JSON
// and text forms. `depthcue stats` and the study export share it, so both say the same.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/data/anova.h"
#include "study/data/correlation.h"
#include "study/data/descriptive.h"
#include "study/data/grouping.h"
#include "study/data/posthoc.h"

namespace dc::study {

struct AnovaReport {
  std::vector<std::string> groupNames;
  std::vector<Descriptive> groupStats;
  OneWayAnova oneWay;
  std::optional<WelchAnova> welch;
  std::string welchSkipped;  // why Welch could not run (constant or singleton groups)
  std::vector<PairComparison> tukey;
  std::string tukeySkipped;
  std::optional<SubjectMatrix> subjects;
  std::optional<RepeatedMeasures> repeated;
  std::vector<PairComparison> pairedHolm, pairedBonferroni;
};

// groups hold values shifted by `offset` (decimal_parse.h); subjects, when given, the
// subject × condition matrix of the same values. Errors are those of oneWayAnova and, with
// subjects, repeatedMeasuresAnova; Welch and Tukey failures are recorded, not fatal.
[[nodiscard]] Result<AnovaReport> analyseGroups(const Groups& groups, double offset,
                                                const SubjectMatrix* subjects = nullptr);

// DESIGN.md keys: F, df_between, df_within, p, ss_between, ss_within, eta_squared; plus
// p_bound (null, or the bound when p underflowed: p < p_bound), and with subjects rm_F,
// rm_df_conditions, rm_df_error, rm_p, epsilon_gg, p_gg, epsilon_hf, p_hf, mauchly_*,
// partial/generalized eta squared. JSON has no inf or NaN: NaN (undefined) is written as
// null, +inf and -inf as the strings "inf" and "-inf" (see jsonNumber).
[[nodiscard]] nlohmann::json toJson(const AnovaReport& report);
[[nodiscard]] std::string toText(const AnovaReport& report);

// {r, n, t, df, p, p_bound, ci_low, ci_high, ci_level, significant}.
[[nodiscard]] nlohmann::json toJson(const Pearson& p);
[[nodiscard]] std::string toText(const Pearson& p);

// "p = 0.0123" or "p < 1e-300".
[[nodiscard]] std::string formatP(const PValue& p);
// A finite number as a JSON number, NaN as null, ±inf as the string "inf" / "-inf" (so an
// infinite F of groups without spread reads differently from the undefined F of equal values).
[[nodiscard]] nlohmann::json jsonNumber(double v);
// j.dump(2) that never throws: bytes of the input (CSV labels) that are not UTF-8 are written
// as U+FFFD, the replacement character, as the JSON text must be UTF-8.
[[nodiscard]] std::string dumpJson(const nlohmann::json& j);

}  // namespace dc::study
