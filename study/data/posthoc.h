// Post-hoc pairwise comparisons after an ANOVA: Tukey's HSD (Tukey–Kramer for unequal n) for
// independent groups, and t-tests (paired for repeated measures, pooled-SD otherwise) with
// Bonferroni or Holm adjustment.
#pragma once

#include <span>
#include <vector>

#include "study/data/distributions.h"
#include "volume/base/result.h"

namespace dc::study {

struct PairComparison {
  std::size_t a = 0, b = 0;  // group (condition) indices, a < b
  double diff = 0;           // mean(a) − mean(b)
  double statistic = 0;      // Tukey: q; t-tests: t
  double df = 0;
  PValue p;                      // unadjusted (Tukey: already family-wise)
  PValue pAdjusted;              // Tukey: same as p
  double ciLow = 0, ciHigh = 0;  // Tukey: simultaneous CI of diff at the requested level
};

// Tukey HSD from the one-way ANOVA's pooled MS_within; q = |diff| / sqrt(MS_w/2·(1/n_a+1/n_b)).
// Errors as oneWayAnova. When MS_within is 0 a pair that differs has q = +inf and p = 0
// (below the floor, as fUpper reports F = inf); a pair with equal means has q = NaN.
[[nodiscard]] Result<std::vector<PairComparison>> tukeyHsd(
    std::span<const std::vector<double>> groups, double confidence = 0.95);

enum class Adjustment { kBonferroni, kHolm };

// Paired t-tests between every pair of conditions of data[subject][condition].
[[nodiscard]] Result<std::vector<PairComparison>> pairedTTests(
    std::span<const std::vector<double>> data, Adjustment adjustment);

// Two-sample t-tests with the pooled SD of all groups (R's pairwise.t.test default).
[[nodiscard]] Result<std::vector<PairComparison>> pooledTTests(
    std::span<const std::vector<double>> groups, Adjustment adjustment);

// Bonferroni: min(1, m·p). Holm (1979): step-down, monotone. Bounds scale the same way.
void adjustPValues(std::vector<PairComparison>& pairs, Adjustment adjustment);

}  // namespace dc::study
