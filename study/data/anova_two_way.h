// Two-factor repeated-measures ANOVA (both factors within subjects, e.g. system × cue): the
// two main effects and their interaction, each tested against its own subject interaction
// (R's aov(y ~ A*B + Error(subject/(A*B)))), with Mauchly's test and the Greenhouse–Geisser
// and Huynh–Feldt corrections per effect.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "study/data/distributions.h"
#include "study/data/sphericity.h"
#include "volume/base/result.h"

namespace dc::study {

struct WithinEffect {
  double ss = 0, df = 0, ms = 0;                 // the effect
  double ssError = 0, dfError = 0, msError = 0;  // effect × subject
  double f = 0;  // +inf when the effect's error term is zero; NaN when both are zero
  PValue p;
  double partialEtaSquared = 0;      // SS / (SS + SS_error)
  double generalizedEtaSquared = 0;  // SS / (SS + SS_subjects + every error SS), all-within
  Sphericity sphericity;
  PValue pGG, pHF;  // with df and df_error times the epsilon (as p where not applicable)
  std::string note;
};

struct TwoWayRepeatedMeasures {
  std::size_t subjects = 0, levelsA = 0, levelsB = 0;
  double ssSubjects = 0, ssTotal = 0;
  std::array<WithinEffect, 3> effects;  // A, B, A × B
};

// data[subject][a * levelsB + b]: one value per subject and cell (average replicates first).
// Errors: < 2 subjects, a factor with < 2 levels, ragged rows, non-finite values. Values of
// any finite magnitude (the squares are formed on the values times 2^-e). A sum of squares
// below the inputs' rounding, N·(8ε·max|y − ȳ|)², is taken as exactly 0, so exactly additive
// data give F = +inf (or NaN without an effect), not a ratio of rounding residue.
[[nodiscard]] Result<TwoWayRepeatedMeasures> twoWayRepeatedMeasures(
    std::span<const std::vector<double>> data, std::size_t levelsA, std::size_t levelsB);

}  // namespace dc::study
