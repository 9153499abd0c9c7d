#include "study/data/studentized_range.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/tools/roots.hpp>

namespace dc::study {
namespace {

constexpr double kRangeNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;
constexpr double kInfiniteDf = 1e15;  // 1/df below double rounding: use the df = ∞ limit
constexpr double kHalfWidth = 8.5;    // φ(8.5)² ≈ 1e-32: the integrand is negligible beyond

double phi(double z) {
  return kInvSqrt2Pi * std::exp(-0.5 * z * z);
}
double lowerTail(double x) {
  return 0.5 * std::erfc(-x * kInvSqrt2);
}  // Φ(x)

// Fixed 20-point Gauss–Legendre on ten pieces of [w/2 − 8.5, w/2 + 8.5], where both
// integrands live: φ(z)·φ(z − w) peaks at w/2.
template <class F>
double integrateAroundHalf(double w, F&& f) {
  constexpr int kPieces = 10;
  constexpr double kStep = 2.0 * kHalfWidth / kPieces;
  const double lo = 0.5 * w - kHalfWidth;
  double sum = 0.0;
  for (int i = 0; i < kPieces; ++i)
    sum += boost::math::quadrature::gauss<double, 20>::integrate(f, lo + i * kStep,
                                                                 lo + (i + 1) * kStep);
  return sum;
}

// 1 − P∞(w; k).
double rangeSfInfinite(double w, int k) {
  if (w <= 0.0) return 1.0;
  const double km1 = k - 1;
  auto f = [&](double z) {
    const double a = lowerTail(z);
    if (a <= 0.0) return 0.0;
    const double ratio = lowerTail(z - w) / a;  // B / A in [0, 1]
    const double tail = -std::expm1(km1 * std::log1p(-ratio));
    return phi(z) * std::pow(a, km1) * tail;
  };
  return std::min(1.0, k * integrateAroundHalf(w, f));
}

// P∞(w; k), integrated directly where it is small.
double rangeCdfInfinite(double w, int k) {
  if (w <= 0.0) return 0.0;
  const double sf = rangeSfInfinite(w, k);
  if (sf < 0.5) return 1.0 - sf;
  const double km1 = k - 1;
  auto f = [&](double z) {
    // Φ(z) − Φ(z − w), from the upper tails when both are near 1.
    const double d =
        z > 0.5 * w ? lowerTail(w - z) - lowerTail(-z) : lowerTail(z) - lowerTail(z - w);
    return d > 0.0 ? phi(z) * std::pow(d, km1) : 0.0;
  };
  return std::max(0.0, k * integrateAroundHalf(w, f));
}

// log of f_df(s) / f_df(mode) for s = sqrt(χ²_df / df), in a form that stays exact for
// huge df: (df − 1)·log(s/mode) − (df/2)·(s² − mode²), s = mode + sd·u.
double relativeLogDensity(double u, double mode, double sd, double df) {
  const double ds = sd * u;
  return (df - 1.0) * std::log1p(ds / mode) - 0.5 * df * ds * (2.0 * mode + ds);
}

// ∫ f_df(s) g(q·s) ds / ∫ f_df(s) ds on short pieces of u = (s − mode)/sd, 20-point
// Gauss–Legendre each, out to where the density has fallen by e^−45 (e^−270 below the mode).
// Normalising by the same rule removes the Γ-function constant, which cancels badly for large df.
template <class G>
double mixOverS(double q, double df, G&& g) {
  const double mode = std::sqrt(std::max(df - 1.0, 0.5) / df);
  const double sd = 1.0 / std::sqrt(2.0 * df);
  constexpr double kDrop = -45.0;
  double uLo = 0.0, uHi = 0.0;
  // Below the mode the upper tail of g grows as s shrinks, so reach much further down.
  while (uLo > -mode / sd + 1.0 && relativeLogDensity(uLo - 1.0, mode, sd, df) > 6.0 * kDrop)
    uLo -= 1.0;
  uLo = std::max(uLo - 1.0, -mode / sd);
  while (relativeLogDensity(uHi + 1.0, mode, sd, df) > kDrop) uHi += 1.0;
  uHi += 1.0;
  double mass = 0.0, sum = 0.0;
  auto density = [&](double u) { return std::exp(relativeLogDensity(u, mode, sd, df)); };
  const double step = df < 10.0 ? 0.25 : 1.0;  // small df: s^(df−1) near 0 needs finer pieces
  for (double a = uLo; a < uHi; a += step) {
    const double b = std::min(a + step, uHi);
    mass += boost::math::quadrature::gauss<double, 20>::integrate(density, a, b);
    sum += boost::math::quadrature::gauss<double, 20>::integrate(
        [&](double u) { return density(u) * g(q * (mode + sd * u)); }, a, b);
  }
  return sum / mass;
}

bool validArgs(double q, int k, double df) {
  return !std::isnan(q) && k >= 2 && df >= 1.0 && !std::isnan(df);
}

}  // namespace

double studentizedRangeSf(double q, int k, double df) {
  if (!validArgs(q, k, df)) return kRangeNaN;
  if (q <= 0.0) return 1.0;
  if (std::isinf(q)) return 0.0;
  if (df > kInfiniteDf) return rangeSfInfinite(q, k);
  const double v = mixOverS(q, df, [k](double w) { return rangeSfInfinite(w, k); });
  return std::clamp(v, 0.0, 1.0);
}

double studentizedRangeCdf(double q, int k, double df) {
  if (!validArgs(q, k, df)) return kRangeNaN;
  if (q <= 0.0) return 0.0;
  if (std::isinf(q)) return 1.0;
  const double sf = studentizedRangeSf(q, k, df);
  if (sf < 0.5) return 1.0 - sf;
  if (df > kInfiniteDf) return rangeCdfInfinite(q, k);
  const double v = mixOverS(q, df, [k](double w) { return rangeCdfInfinite(w, k); });
  return std::clamp(v, 0.0, 1.0);
}

double studentizedRangeUpperQuantile(double upperTail, int k, double df) {
  if (!(upperTail > 0.0 && upperTail < 1.0) || k < 2 || !(df >= 1.0)) return kRangeNaN;
  // sf falls from 1 at q = 0; bracket, then TOMS 748 on log(sf) − log(upperTail).
  auto f = [&](double q) { return std::log(studentizedRangeSf(q, k, df)) - std::log(upperTail); };
  double lo = 0.01, hi = 8.0;
  while (f(hi) > 0.0 && hi < 1e6) {
    lo = hi;
    hi *= 2.0;
  }
  std::uintmax_t iterations = 60;
  auto tol = boost::math::tools::eps_tolerance<double>(40);
  auto [a, b] = boost::math::tools::toms748_solve(f, lo, hi, tol, iterations);
  return 0.5 * (a + b);
}

}  // namespace dc::study
