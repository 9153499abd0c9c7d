// Sphericity of one within-subject effect: Mauchly's test and the Greenhouse–Geisser and
// Huynh–Feldt epsilons, from the covariance of the effect's orthonormal contrast scores.
// Shared by the one-factor and the two-factor repeated-measures ANOVA.
#pragma once

#include <string>
#include <vector>

#include "study/data/distributions.h"

namespace dc::study {

struct Sphericity {
  // False for an effect with one degree of freedom (two levels): sphericity holds trivially,
  // W = 1, the epsilons are 1 and Mauchly's chi-square, df and p are NaN (not applicable).
  bool applicable = true;
  double mauchlyW = 0, mauchlyChi2 = 0, mauchlyDf = 0;
  PValue mauchlyP;
  double epsilonGG = 1, epsilonHF = 1, epsilonLowerBound = 1;
  std::string note;  // why Mauchly's test could not run, empty otherwise
};

// t = C'SC (p × p, p >= 1) of the sample covariance S of `subjects` subjects. A zero trace
// (no error variation) makes every statistic NaN.
[[nodiscard]] Sphericity sphericityOf(const std::vector<std::vector<double>>& t,
                                      std::size_t subjects);

}  // namespace dc::study
