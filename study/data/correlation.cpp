#include "study/data/correlation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "study/data/descriptive.h"
#include "volume/base/format.h"

namespace dc::study {

Result<Pearson> pearson(std::span<const double> x, std::span<const double> y, double ciLevel) {
  if (x.size() != y.size())
    return makeError(ErrorCode::kBadInput,
                     strf("x has %zu values but y has %zu", x.size(), y.size()));
  if (x.size() < 3)
    return makeError(ErrorCode::kBadInput,
                     strf("a correlation test needs at least 3 pairs, got %zu", x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      return makeError(ErrorCode::kBadInput, strf("pair %zu is not finite", i + 1));
  const double mx = accurateMean(x), my = accurateMean(y);
  // Deviations scaled by their largest magnitude, so squares neither overflow nor underflow.
  double ax = 0.0, ay = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ax = std::max(ax, std::fabs(x[i] - mx));
    ay = std::max(ay, std::fabs(y[i] - my));
  }
  if (ax == 0.0 || ay == 0.0)
    return makeError(ErrorCode::kBadInput,
                     strf("%s is constant: the correlation is undefined", ax == 0.0 ? "x" : "y"));
  CompensatedSum cxx, cyy, cxy;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = (x[i] - mx) / ax, dy = (y[i] - my) / ay;
    cxx.add(dx * dx);
    cyy.add(dy * dy);
    cxy.add(dx * dy);
  }
  const double sxx = cxx.value(), syy = cyy.value(), sxy = cxy.value();
  Pearson p;
  p.n = x.size();
  p.df = static_cast<double>(p.n) - 2.0;
  p.ciLevel = ciLevel;
  // One sqrt of the product: sqrt(fl(s·s)) == s, so perfectly linear data give r = ±1.
  p.r = std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
  const double oneMinusR2 = (1.0 - p.r) * (1.0 + p.r);  // no cancellation near |r| = 1
  p.t = oneMinusR2 > 0.0 ? p.r * std::sqrt(p.df / oneMinusR2)
                         : std::copysign(std::numeric_limits<double>::infinity(), p.r);
  p.p = tTwoSided(p.t, p.df);
  if (p.n > 3 && std::fabs(p.r) < 1.0) {
    const double z = std::atanh(p.r);
    const double half =
        normalUpperQuantile(0.5 * (1.0 - ciLevel)) / std::sqrt(static_cast<double>(p.n) - 3.0);
    p.ciLow = std::tanh(z - half);
    p.ciHigh = std::tanh(z + half);
  } else if (p.n > 3) {
    p.ciLow = p.ciHigh = p.r;  // a perfect correlation: the interval collapses
  } else {
    p.ciLow = p.ciHigh = std::numeric_limits<double>::quiet_NaN();
  }
  return p;
}

}  // namespace dc::study
