// The two-factor repeated-measures analysis of a tidy CSV (`stats anova --within A,B`, and
// system × cue in the study export): cells averaged per subject, the ANOVA of
// anova_two_way.h, and its JSON and text forms.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/data/anova_two_way.h"
#include "study/data/csv.h"

namespace dc::study {

struct TwoWayReport {
  std::array<std::string, 2> factors;
  std::array<std::vector<std::string>, 2> levels;  // in order of first appearance
  std::size_t subjects = 0;
  std::size_t replicatedCells = 0;  // subject × cell means over more than one row
  TwoWayRepeatedMeasures anova;
};

// Errors name the file: unknown columns, a factor with one level, a subject missing a cell
// (naming both), and those of twoWayRepeatedMeasures.
[[nodiscard]] Result<TwoWayReport> twoWayFromCsv(const CsvTable& table, std::string_view factorA,
                                                 std::string_view factorB, std::string_view subject,
                                                 std::string_view value);

// {design, subjects, factors: [{name, levels}], effects: [{effect, F, df, df_error, p,
// p_bound, ss, ss_error, partial_eta_squared, generalized_eta_squared,
// sphericity_applicable, mauchly_w, mauchly_chi2, mauchly_df, mauchly_p, epsilon_gg, p_gg,
// epsilon_hf, p_hf, note}]}; numbers as jsonNumber writes them.
[[nodiscard]] nlohmann::json toJson(const TwoWayReport& report);
[[nodiscard]] std::string toText(const TwoWayReport& report);
// "A", "B" or "A x B" for effect 0, 1, 2.
[[nodiscard]] std::string effectName(const TwoWayReport& report, std::size_t effect);

}  // namespace dc::study
