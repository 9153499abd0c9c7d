// Descriptive statistics of one sample: the cells of seed 004 Table 4 (n, mean, SD) plus
// median and quartiles.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "volume/base/result.h"

namespace dc::study {

struct Descriptive {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // denominator n - 1; NaN (documented) when n == 1
  double variance = 0.0;
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0;  // quantile type 7 (R default)
};

// Two-pass mean with a correction term, then mean-centred squares. `offset` is added to the
// location statistics (mean, quantiles, min, max) when x holds values shifted by an exact
// decimal offset (decimal_parse.h). Empty input or a non-finite value is an error.
[[nodiscard]] Result<Descriptive> describe(std::span<const double> x, double offset = 0.0);

// Neumaier's compensated sum: the rounding error of each addition is carried along, so
// long sums (10^6 trials, NumAcc's 1001 values of ±0.1) keep full precision.
class CompensatedSum {
 public:
  void add(double v) {
    const double t = sum_ + v;
    compensation_ += std::fabs(sum_) >= std::fabs(v) ? (sum_ - t) + v : (v - t) + sum_;
    sum_ = t;
  }
  [[nodiscard]] double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

// Mean with a second-pass correction: sum(x)/n + sum(x - m)/n.
[[nodiscard]] double accurateMean(std::span<const double> x);
// Sum of squared deviations from m.
[[nodiscard]] double centredSumSquares(std::span<const double> x, double m);

// Power-of-two scaling for data at any magnitude: the exponent e of the largest |x| (0 when
// every value is zero), and the samples times 2^-e. The scaling is exact, so every statistic
// computed on the scaled values equals the unscaled one bit for bit wherever the unscaled
// arithmetic neither overflows nor underflows, and squares of values near 1e±300 stay finite.
[[nodiscard]] int magnitudeExponent(std::span<const std::vector<double>> samples);
[[nodiscard]] std::vector<std::vector<double>> scaledByPowerOfTwo(
    std::span<const std::vector<double>> samples, int exponent);

// Quantile of sorted data, type 7: h = (n - 1) p, linear between neighbours.
[[nodiscard]] double quantileSorted(std::span<const double> sorted, double p);

}  // namespace dc::study
