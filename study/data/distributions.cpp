#include "study/data/distributions.h"

#include <cmath>
#include <exception>
#include <limits>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace dc::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PValue floored(double p) {
  if (std::isnan(p)) return {kNaN, 0.0};
  if (p < kPFloor) return {0.0, kPFloor};
  return {p, 0.0};
}

// Boost throws on domain errors; a statistic outside the domain reads as "no p-value".
template <class F>
PValue guarded(F&& f) {
  try {
    return floored(f());
  } catch (const std::exception&) {
    return {kNaN, 0.0};
  }
}

}  // namespace

PValue fUpper(double f, double df1, double df2) {
  if (std::isnan(f) || !(df1 > 0.0) || !(df2 > 0.0)) return {kNaN, 0.0};
  if (f <= 0.0) return {1.0, 0.0};
  if (std::isinf(f)) return {0.0, kPFloor};
  return guarded([&] {
    return boost::math::cdf(boost::math::complement(boost::math::fisher_f(df1, df2), f));
  });
}

PValue tTwoSided(double t, double df) {
  if (std::isnan(t) || !(df > 0.0)) return {kNaN, 0.0};
  if (std::isinf(t)) return {0.0, kPFloor};
  return guarded([&] {
    const double half =
        boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::fabs(t)));
    return 2.0 * half;
  });
}

PValue chiSquaredUpper(double x, double df) {
  if (std::isnan(x) || !(df > 0.0)) return {kNaN, 0.0};
  if (x <= 0.0) return {1.0, 0.0};
  if (std::isinf(x)) return {0.0, kPFloor};
  return guarded(
      [&] { return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), x)); });
}

double normalUpperQuantile(double upperTail) {
  if (!(upperTail > 0.0 && upperTail < 1.0)) return kNaN;
  return boost::math::quantile(boost::math::complement(boost::math::normal(), upperTail));
}

double tUpperQuantile(double upperTail, double df) {
  if (!(upperTail > 0.0 && upperTail < 1.0) || !(df > 0.0)) return kNaN;
  return boost::math::quantile(boost::math::complement(boost::math::students_t(df), upperTail));
}

}  // namespace dc::study
