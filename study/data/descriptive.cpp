#include "study/data/descriptive.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volume/base/format.h"

namespace dc::study {

double accurateMean(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(x.size());
  CompensatedSum sum;
  for (double v : x) sum.add(v);
  const double m = sum.value() / n;
  CompensatedSum correction;
  for (double v : x) correction.add(v - m);
  return m + correction.value() / n;
}

double centredSumSquares(std::span<const double> x, double m) {
  CompensatedSum ss;
  for (double v : x) {
    const double d = v - m;
    ss.add(d * d);
  }
  return ss.value();
}

int magnitudeExponent(std::span<const std::vector<double>> samples) {
  double largest = 0.0;
  for (const auto& s : samples)
    for (double v : s)
      if (std::isfinite(v)) largest = std::max(largest, std::fabs(v));
  return largest > 0.0 ? std::ilogb(largest) : 0;
}

std::vector<std::vector<double>> scaledByPowerOfTwo(std::span<const std::vector<double>> samples,
                                                    int exponent) {
  std::vector<std::vector<double>> out(samples.begin(), samples.end());
  if (exponent == 0) return out;
  for (auto& s : out)
    for (double& v : s) v = std::ldexp(v, -exponent);
  return out;
}

double quantileSorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = h - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

Result<Descriptive> describe(std::span<const double> x, double offset) {
  if (x.empty()) return makeError(ErrorCode::kBadInput, "no values to describe");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      return makeError(ErrorCode::kBadInput, strf("value %zu is not finite", i + 1));
  Descriptive d;
  d.n = x.size();
  // Everything on values scaled by a power of two, so that sums, squares and quantile steps
  // of data near the double range stay finite; scaled back exactly (variance may overflow).
  const std::vector<double> one(x.begin(), x.end());
  const int e = magnitudeExponent(std::span(&one, 1));
  std::vector<double> sorted = std::move(scaledByPowerOfTwo(std::span(&one, 1), e)[0]);
  const double m = accurateMean(sorted);
  d.mean = std::ldexp(m, e) + offset;
  if (d.n > 1) {
    const double v = centredSumSquares(sorted, m) / static_cast<double>(d.n - 1);
    d.variance = std::ldexp(v, 2 * e);
    d.sd = std::ldexp(std::sqrt(v), e);
  } else {
    d.variance = d.sd = std::numeric_limits<double>::quiet_NaN();
  }
  std::sort(sorted.begin(), sorted.end());
  auto unscaled = [&](double v) { return std::ldexp(v, e) + offset; };
  d.min = unscaled(sorted.front());
  d.max = unscaled(sorted.back());
  d.q1 = unscaled(quantileSorted(sorted, 0.25));
  d.median = unscaled(quantileSorted(sorted, 0.5));
  d.q3 = unscaled(quantileSorted(sorted, 0.75));
  return d;
}

}  // namespace dc::study
