// Analysis of variance: one-way (seed 004's F(2,21) tests), Welch's heteroscedastic one-way,
// and one-factor repeated measures with Mauchly's test and Greenhouse–Geisser / Huynh–Feldt
// corrections. Sums of squares are two-pass and mean-centred; feed values shifted by an exact
// decimal offset (decimal_parse.h) for stiff data — every statistic here is shift-invariant.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "study/data/distributions.h"
#include "volume/base/result.h"

namespace dc::study {

struct OneWayAnova {
  std::size_t groups = 0, n = 0;
  double ssBetween = 0, ssWithin = 0, ssTotal = 0;
  double dfBetween = 0, dfWithin = 0;
  double msBetween = 0, msWithin = 0;
  double f = 0;  // +inf when groups differ but have no spread; NaN when all values are equal
  PValue p;
  double etaSquared = 0;    // SS_between / SS_total
  double omegaSquared = 0;  // (SS_b − df_b·MS_w) / (SS_t + MS_w)
  std::string note;         // why F is infinite or NaN, empty otherwise
};

// Errors: fewer than two groups, an empty group, a non-finite value, or no within-group
// degrees of freedom (every group of size 1). Any finite magnitude (1e-300 to 1e300): the
// squares are formed on the values times 2^-e; the sums are scaled back (and may overflow,
// while F, p and the effect sizes stay exact).
[[nodiscard]] Result<OneWayAnova> oneWayAnova(std::span<const std::vector<double>> groups);

struct WelchAnova {
  double f = 0, df1 = 0, df2 = 0;
  PValue p;
};
// Welch (1951). Needs every group to have n >= 2 and a non-zero variance.
[[nodiscard]] Result<WelchAnova> welchAnova(std::span<const std::vector<double>> groups);

struct RepeatedMeasures {
  std::size_t subjects = 0, conditions = 0;
  double ssConditions = 0, ssSubjects = 0, ssError = 0, ssTotal = 0;
  double dfConditions = 0, dfError = 0, msConditions = 0, msError = 0;
  double f = 0;
  PValue p;
  double partialEtaSquared = 0;      // SS_c / (SS_c + SS_e)
  double generalizedEtaSquared = 0;  // SS_c / (SS_c + SS_s + SS_e), Olejnik & Algina 2003
  // Mauchly's sphericity test; with two conditions sphericity holds trivially: W = 1 and the
  // chi-square, df and p are NaN (documented, as in SPSS and R).
  double mauchlyW = 0, mauchlyChi2 = 0, mauchlyDf = 0;
  PValue mauchlyP;
  double epsilonGG = 1, epsilonHF = 1, epsilonLowerBound = 1;
  PValue pGG, pHF;
  std::string note;
};

// data[subject][condition]: one value per subject and condition (average replicates first,
// see subjectMatrix). Errors: < 2 subjects, < 2 conditions, ragged rows, non-finite values.
// errorExactlyZero: the caller has decided from exact input (decimal text, see
// SubjectMatrix::exactlyAdditive) that every residual is zero, so the error term is exactly
// 0 and F is +inf (or NaN without condition effects) instead of a ratio of rounding residue.
// Values of any magnitude: the sums of squares are formed on the values times 2^-e.
[[nodiscard]] Result<RepeatedMeasures> repeatedMeasuresAnova(
    std::span<const std::vector<double>> data, bool errorExactlyZero = false);

}  // namespace dc::study
