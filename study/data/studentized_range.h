// The studentized range distribution (Tukey's q) by numerical integration; Boost.Math has none.
//   P(q; k, df) = ∫₀^∞ f_df(s) P∞(q·s; k) ds,  s = sqrt(χ²_df / df)
//   P∞(w; k)    = k ∫ φ(z) [Φ(z) − Φ(z − w)]^(k−1) dz
// The upper tail is integrated directly, 1 − P∞(w) = k ∫ φ(z) Φ(z)^(k−1) [1 − (1 − B/A)^(k−1)],
// A = Φ(z), B = Φ(z − w), so small p-values keep their relative accuracy.
#pragma once

namespace dc::study {

// k >= 2 groups, df >= 1 (df = +inf allowed). NaN for invalid arguments.
[[nodiscard]] double studentizedRangeCdf(double q, int k, double df);
[[nodiscard]] double studentizedRangeSf(double q, int k, double df);  // 1 - cdf, accurately
// q with P(Q > q) = upperTail (e.g. 0.05 for the HSD critical value).
[[nodiscard]] double studentizedRangeUpperQuantile(double upperTail, int k, double df);

}  // namespace dc::study
