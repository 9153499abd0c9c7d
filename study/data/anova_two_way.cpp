#include "study/data/anova_two_way.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "study/data/descriptive.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

using Matrix = std::vector<std::vector<double>>;
constexpr double kTwoWayNaN = std::numeric_limits<double>::quiet_NaN();

// Orthonormal Helmert contrasts of k >= 2 levels (k × k−1).
Matrix helmert(std::size_t k) {
  Matrix c(k, std::vector<double>(k - 1, 0.0));
  for (std::size_t j = 0; j + 1 < k; ++j) {
    const double scale = 1.0 / std::sqrt(static_cast<double>((j + 1) * (j + 2)));
    for (std::size_t i = 0; i <= j; ++i) c[i][j] = scale;
    c[j + 1][j] = -static_cast<double>(j + 1) * scale;
  }
  return c;
}

// The unit column k × 1 of 1/√k: a main effect averages over the other factor's levels.
Matrix average(std::size_t k) {
  return Matrix(k, std::vector<double>(1, 1.0 / std::sqrt(static_cast<double>(k))));
}

Matrix kronecker(const Matrix& a, const Matrix& b) {
  const std::size_t ra = a.size(), ca = a[0].size(), rb = b.size(), cb = b[0].size();
  Matrix k(ra * rb, std::vector<double>(ca * cb));
  for (std::size_t i = 0; i < ra; ++i)
    for (std::size_t j = 0; j < ca; ++j)
      for (std::size_t r = 0; r < rb; ++r)
        for (std::size_t c = 0; c < cb; ++c) k[i * rb + r][j * cb + c] = a[i][j] * b[r][c];
  return k;
}

// One within effect from its orthonormal contrasts C (cells × p): SS = n·|C'm|², the error
// SS = Σ_i |C'(y_i − m)|², and the sphericity of T = Z'Z/(n − 1) of the scores Z.
WithinEffect effectOf(std::span<const std::vector<double>> data, std::span<const double> means,
                      const Matrix& c) {
  const std::size_t n = data.size(), cells = means.size(), p = c[0].size();
  WithinEffect e;
  CompensatedSum ss;
  for (std::size_t j = 0; j < p; ++j) {
    CompensatedSum proj;
    for (std::size_t k = 0; k < cells; ++k) proj.add(c[k][j] * means[k]);
    ss.add(proj.value() * proj.value());
  }
  e.ss = static_cast<double>(n) * ss.value();
  Matrix z(n, std::vector<double>(p));
  CompensatedSum ssError;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < p; ++j) {
      CompensatedSum s;
      for (std::size_t k = 0; k < cells; ++k) s.add(c[k][j] * (data[i][k] - means[k]));
      z[i][j] = s.value();
      ssError.add(z[i][j] * z[i][j]);
    }
  e.ssError = ssError.value();
  Matrix t(p, std::vector<double>(p, 0.0));
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) {
      CompensatedSum s;
      for (std::size_t i = 0; i < n; ++i) s.add(z[i][a] * z[i][b]);
      t[a][b] = s.value() / static_cast<double>(n - 1);
    }
  e.sphericity = sphericityOf(t, n);
  e.df = static_cast<double>(p);
  e.dfError = static_cast<double>(p * (n - 1));
  return e;
}

void test(WithinEffect& e) {
  e.ms = e.ss / e.df;
  e.msError = e.ssError / e.dfError;
  e.partialEtaSquared = e.ss / (e.ss + e.ssError);
  if (e.ssError == 0.0 && e.ss == 0.0) {
    e.f = kTwoWayNaN;
    e.p = e.pGG = e.pHF = {kTwoWayNaN, 0.0};
    e.note = "no variation in the effect or its error term: F is undefined (NaN)";
    return;
  }
  e.f = e.ssError == 0.0 ? std::numeric_limits<double>::infinity() : e.ms / e.msError;
  if (e.ssError == 0.0) e.note = "the error term is zero: F is infinite";
  e.p = fUpper(e.f, e.df, e.dfError);
  auto corrected = [&](double eps) {
    return std::isnan(eps) ? e.p : fUpper(e.f, eps * e.df, eps * e.dfError);
  };
  e.pGG = corrected(e.sphericity.epsilonGG);
  e.pHF = corrected(e.sphericity.epsilonHF);
}

}  // namespace

Result<TwoWayRepeatedMeasures> twoWayRepeatedMeasures(std::span<const std::vector<double>> input,
                                                      std::size_t levelsA, std::size_t levelsB) {
  const std::size_t n = input.size(), cells = levelsA * levelsB;
  if (n < 2) return makeError(ErrorCode::kBadInput, "repeated measures need at least two subjects");
  if (levelsA < 2 || levelsB < 2)
    return makeError(
        ErrorCode::kBadInput,
        strf("a two-way design needs two levels per factor (got %zu and %zu)", levelsA, levelsB));
  for (std::size_t i = 0; i < n; ++i) {
    if (input[i].size() != cells)
      return makeError(ErrorCode::kBadInput, strf("subject %zu has %zu cells, expected %zu", i + 1,
                                                  input[i].size(), cells));
    for (double v : input[i])
      if (!std::isfinite(v))
        return makeError(ErrorCode::kBadInput, strf("subject %zu has a non-finite value", i + 1));
  }
  // Squares of values beyond ~1e154 overflow: work on the values times 2^-e, scale back.
  const int e = magnitudeExponent(input);
  const Matrix scaled = scaledByPowerOfTwo(input, e);
  const std::span<const std::vector<double>> data = scaled;
  std::vector<double> means(cells);
  for (std::size_t k = 0; k < cells; ++k) {
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = data[i][k];
    means[k] = accurateMean(col);
  }
  TwoWayRepeatedMeasures r;
  r.subjects = n;
  r.levelsA = levelsA;
  r.levelsB = levelsB;
  const Matrix ca = helmert(levelsA), cb = helmert(levelsB);
  r.effects[0] = effectOf(data, means, kronecker(ca, average(levelsB)));
  r.effects[1] = effectOf(data, means, kronecker(average(levelsA), cb));
  r.effects[2] = effectOf(data, means, kronecker(ca, cb));
  const double grand = accurateMean(means);
  CompensatedSum ssSubjects, ssTotal;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = accurateMean(data[i]) - grand;
    ssSubjects.add(static_cast<double>(cells) * d * d);
    for (double v : data[i]) ssTotal.add((v - grand) * (v - grand));
  }
  r.ssSubjects = ssSubjects.value();
  r.ssTotal = ssTotal.value();
  // Sums of squares at the level of the inputs' own rounding are zero: the contrasts are
  // irrational (1/√k), so exactly additive data leaves ~1e-32 residue, not an error term.
  double maxDeviation = 0.0;
  for (const auto& row : data)
    for (double v : row) maxDeviation = std::max(maxDeviation, std::fabs(v - grand));
  const double eps = 8.0 * std::numeric_limits<double>::epsilon() * maxDeviation;
  const double floor = static_cast<double>(n * cells) * eps * eps;
  for (WithinEffect& w : r.effects) {
    if (w.ss <= floor) w.ss = 0.0;
    if (w.ssError <= floor) w.ssError = 0.0;
  }
  double allErrors = r.ssSubjects;
  for (const WithinEffect& w : r.effects) allErrors += w.ssError;
  for (WithinEffect& w : r.effects) {
    test(w);
    w.generalizedEtaSquared = w.ss / (w.ss + allErrors);  // Olejnik & Algina (2003), Table 2
    for (double* v : {&w.ss, &w.ms, &w.ssError, &w.msError}) *v = std::ldexp(*v, 2 * e);
  }
  r.ssSubjects = std::ldexp(r.ssSubjects, 2 * e);
  r.ssTotal = std::ldexp(r.ssTotal, 2 * e);
  return r;
}

}  // namespace dc::study
