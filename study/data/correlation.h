// Pearson's product-moment correlation (seed 004 Table 5: time against accuracy per system
// and cue) with its t test and a Fisher-z confidence interval.
#pragma once

#include <span>
#include <string>

#include "study/data/distributions.h"
#include "volume/base/result.h"

namespace dc::study {

struct Pearson {
  std::size_t n = 0;
  double r = 0;
  double t = 0;                  // r·sqrt(df / ((1 − r)(1 + r))); ±inf when |r| = 1
  double df = 0;                 // n − 2
  PValue p;                      // two-sided; |r| = 1 gives p = 0 reported as a bound
  double ciLow = 0, ciHigh = 0;  // Fisher z: tanh(atanh r ± z_{α/2}/sqrt(n − 3)); NaN if n = 3
  double ciLevel = 0.95;
  [[nodiscard]] bool significant(double alpha = 0.05) const {
    return p.belowFloor() || p.p < alpha;
  }
};

// Two-pass centred cross-products. Errors: sizes differ, n < 3, a non-finite value, or a
// constant x or y (r undefined).
[[nodiscard]] Result<Pearson> pearson(std::span<const double> x, std::span<const double> y,
                                      double ciLevel = 0.95);

}  // namespace dc::study
