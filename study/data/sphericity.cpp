#include "study/data/sphericity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dc::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Determinant of a small symmetric matrix by Gaussian elimination with partial pivoting.
double determinant(std::vector<std::vector<double>> a) {
  const std::size_t n = a.size();
  double det = 1.0;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
    if (a[pivot][c] == 0.0) return 0.0;
    if (pivot != c) {
      std::swap(a[pivot], a[c]);
      det = -det;
    }
    det *= a[c][c];
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
    }
  }
  return det;
}

}  // namespace

// Mauchly's W and its chi-square approximation (the form R's mauchly.test uses), and the
// Greenhouse–Geisser and Huynh–Feldt epsilons, from T = C'SC.
Sphericity sphericityOf(const std::vector<std::vector<double>>& t, std::size_t subjects) {
  Sphericity rm;
  const double p = static_cast<double>(t.size());
  double trace = 0.0, trace2 = 0.0;
  for (std::size_t a = 0; a < t.size(); ++a) {
    trace += t[a][a];
    for (std::size_t b = 0; b < t.size(); ++b) trace2 += t[a][b] * t[b][a];
  }
  rm.epsilonLowerBound = 1.0 / p;
  if (!(trace > 0.0)) {
    rm.epsilonGG = rm.epsilonHF = kNaN;
    rm.mauchlyW = rm.mauchlyChi2 = rm.mauchlyDf = kNaN;
    rm.mauchlyP = {kNaN, 0.0};
    return rm;
  }
  rm.epsilonGG = std::min(1.0, trace * trace / (p * trace2));
  const double n = static_cast<double>(subjects);
  // Huynh & Feldt (1976) for one group (equal to Lecoutre's 1991 correction there).
  const double hf = (n * p * rm.epsilonGG - 2.0) / (p * (n - 1.0 - p * rm.epsilonGG));
  rm.epsilonHF = hf > 0.0 ? std::min(1.0, hf) : rm.epsilonGG;
  if (t.size() == 1) {
    rm.applicable = false;
    rm.mauchlyW = 1.0;
    rm.mauchlyChi2 = rm.mauchlyDf = kNaN;
    rm.mauchlyP = {kNaN, 0.0};
    return rm;
  }
  const double det = determinant(t);
  const double residualDf = n - 1.0;
  rm.mauchlyDf = p * (p + 1.0) / 2.0 - 1.0;
  if (!(det > 0.0) || residualDf < p) {
    rm.mauchlyW = 0.0;
    rm.mauchlyChi2 = kNaN;
    rm.mauchlyP = {kNaN, 0.0};
    rm.note += "Mauchly's test needs a non-singular covariance (more subjects than conditions); ";
    return rm;
  }
  const double logW = std::log(det) - p * std::log(trace / p);
  rm.mauchlyW = std::exp(logW);
  const double rho = 1.0 - (2.0 * p * p + p + 2.0) / (6.0 * p * residualDf);
  const double w2 = (p + 2.0) * (p - 1.0) * (p - 2.0) *
                    (2.0 * p * p * p + 6.0 * p * p + 3.0 * p + 2.0) /
                    (288.0 * std::pow(residualDf * p * rho, 2.0));
  rm.mauchlyChi2 = -residualDf * rho * logW;
  const PValue pr1 = chiSquaredUpper(rm.mauchlyChi2, rm.mauchlyDf);
  const PValue pr2 = chiSquaredUpper(rm.mauchlyChi2, rm.mauchlyDf + 4.0);
  const double pv = pr1.p + w2 * (pr2.p - pr1.p);
  rm.mauchlyP = pr1.belowFloor() && pr2.belowFloor() ? pr1 : PValue{std::clamp(pv, 0.0, 1.0), 0.0};
  return rm;
}

}  // namespace dc::study
