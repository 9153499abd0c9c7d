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
  const double m = accurateMean(x);
  d.mean = m + offset;
  if (d.n > 1) {
    d.variance = centredSumSquares(x, m) / static_cast<double>(d.n - 1);
    d.sd = std::sqrt(d.variance);
  } else {
    d.variance = d.sd = std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  d.min = sorted.front() + offset;
  d.max = sorted.back() + offset;
  d.q1 = quantileSorted(sorted, 0.25) + offset;
  d.median = quantileSorted(sorted, 0.5) + offset;
  d.q3 = quantileSorted(sorted, 0.75) + offset;
  return d;
}

}  // namespace dc::study
