// Upper-tail probabilities of the F, t and chi-squared distributions (Boost.Math complements,
// so small p keep their digits) with an explicit floor: a p below kPFloor is reported as a
// bound ("p < 1e-300"), never as a silent 0. The only file that includes Boost distributions.
#pragma once

namespace dc::study {

inline constexpr double kPFloor = 1e-300;

struct PValue {
  double p = 0.0;      // NaN when the statistic is NaN or the degrees of freedom invalid
  double bound = 0.0;  // > 0: p underflowed (or the statistic is infinite) and p < bound
  [[nodiscard]] bool belowFloor() const { return bound > 0.0; }
};

[[nodiscard]] PValue fUpper(double f, double df1, double df2);  // P(F > f)
[[nodiscard]] PValue tTwoSided(double t, double df);            // P(|T| > |t|)
[[nodiscard]] PValue chiSquaredUpper(double x, double df);      // P(X > x)
// z with P(Z > z) = upperTail for the standard normal.
[[nodiscard]] double normalUpperQuantile(double upperTail);
// t with P(T > t) = upperTail.
[[nodiscard]] double tUpperQuantile(double upperTail, double df);

}  // namespace dc::study
