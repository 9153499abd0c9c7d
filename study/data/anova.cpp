#include "study/data/anova.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "study/data/descriptive.h"
#include "study/data/sphericity.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Result<void> checkGroups(std::span<const std::vector<double>> groups) {
  if (groups.size() < 2)
    return makeError(ErrorCode::kBadInput,
                     strf("ANOVA needs at least two groups, got %zu", groups.size()));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty())
      return makeError(ErrorCode::kBadInput, strf("group %zu has no values", g + 1));
    for (std::size_t i = 0; i < groups[g].size(); ++i)
      if (!std::isfinite(groups[g][i]))
        return makeError(ErrorCode::kBadInput,
                         strf("value %zu of group %zu is not finite", i + 1, g + 1));
  }
  return {};
}

// Grand mean over all values, two-pass.
double grandMean(std::span<const std::vector<double>> groups, std::size_t n) {
  CompensatedSum sum;
  for (const auto& g : groups)
    for (double v : g) sum.add(v);
  const double m = sum.value() / static_cast<double>(n);
  CompensatedSum correction;
  for (const auto& g : groups)
    for (double v : g) correction.add(v - m);
  return m + correction.value() / static_cast<double>(n);
}

// {every group constant, every value equal}.
std::pair<bool, bool> constancy(std::span<const std::vector<double>> groups) {
  bool constant = true;
  for (const auto& g : groups)
    for (double v : g) constant = constant && v == g.front();
  bool equal = constant;
  for (const auto& g : groups) equal = equal && g.front() == groups.front().front();
  return {constant, equal};
}

// T = C'SC of the orthonormal Helmert contrasts C (k × k−1) and the sample covariance S.
std::vector<std::vector<double>> contrastCovariance(std::span<const std::vector<double>> data,
                                                    std::span<const double> condMeans) {
  const std::size_t n = data.size(), k = condMeans.size(), p = k - 1;
  // Contrast scores y[i][j] = Σ_c C[c][j]·(x[i][c] − mean_c), then T = Y'Y / (n − 1).
  std::vector<std::vector<double>> y(n, std::vector<double>(p, 0.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < p; ++j) {
      const double scale = 1.0 / std::sqrt(static_cast<double>((j + 1) * (j + 2)));
      double s = 0.0;
      for (std::size_t c = 0; c <= j; ++c) s += data[i][c] - condMeans[c];
      s -= static_cast<double>(j + 1) * (data[i][j + 1] - condMeans[j + 1]);
      y[i][j] = s * scale;
    }
  std::vector<std::vector<double>> t(p, std::vector<double>(p, 0.0));
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) {
      double s = 0.0;
      for (std::size_t i = 0; i < n; ++i) s += y[i][a] * y[i][b];
      t[a][b] = s / static_cast<double>(n - 1);
    }
  return t;
}

// The one-factor design's sphericity statistics (sphericity.h), copied into its result.
void sphericity(const std::vector<std::vector<double>>& t, std::size_t subjects,
                RepeatedMeasures& rm) {
  const Sphericity s = sphericityOf(t, subjects);
  rm.mauchlyW = s.mauchlyW;
  rm.mauchlyChi2 = s.mauchlyChi2;
  rm.mauchlyDf = s.mauchlyDf;
  rm.mauchlyP = s.mauchlyP;
  rm.epsilonGG = s.epsilonGG;
  rm.epsilonHF = s.epsilonHF;
  rm.epsilonLowerBound = s.epsilonLowerBound;
  rm.note += s.note;
}

// The one-way ANOVA of finite groups already scaled to magnitudes near 1.
Result<OneWayAnova> oneWayScaled(std::span<const std::vector<double>> groups) {
  OneWayAnova a;
  a.groups = groups.size();
  for (const auto& g : groups) a.n += g.size();
  a.dfBetween = static_cast<double>(a.groups - 1);
  a.dfWithin = static_cast<double>(a.n - a.groups);
  if (a.dfWithin <= 0.0)
    return makeError(ErrorCode::kBadInput,
                     "every group has a single value: no within-group variation to test against");
  const double grand = grandMean(groups, a.n);
  // Seed 004's one-way ANOVA: SS_b = Σ n_i (m_i − m)², SS_w = ΣΣ (x − m_i)². Each group's
  // offset d_i = m_i − m is averaged from x − m directly, so it keeps its own relative
  // precision (an error in m moves every d_i alike and SS_b only to second order).
  CompensatedSum ssBetween, ssWithin;
  for (const auto& g : groups) {
    const double n = static_cast<double>(g.size());
    CompensatedSum sum;
    for (double v : g) sum.add(v - grand);
    double d = sum.value() / n;
    CompensatedSum correction;
    for (double v : g) correction.add((v - grand) - d);
    d += correction.value() / n;
    ssBetween.add(n * d * d);
    CompensatedSum ss;
    for (double v : g) {
      const double e = (v - grand) - d;
      ss.add(e * e);
    }
    ssWithin.add(ss.value());
  }
  a.ssBetween = ssBetween.value();
  a.ssWithin = ssWithin.value();
  // Decide the degenerate cases from the data, not from rounding residue near zero.
  const auto [allConstant, allEqual] = constancy(groups);
  if (allConstant) a.ssWithin = 0.0;
  if (allEqual) a.ssBetween = 0.0;
  a.ssTotal = a.ssBetween + a.ssWithin;
  a.msBetween = a.ssBetween / a.dfBetween;
  a.msWithin = a.ssWithin / a.dfWithin;
  if (a.ssWithin == 0.0 && a.ssBetween == 0.0) {
    a.f = a.etaSquared = a.omegaSquared = kNaN;
    a.p = {kNaN, 0.0};
    a.note = "all values are equal: F is undefined (NaN)";
    return a;
  }
  a.f = a.ssWithin == 0.0 ? std::numeric_limits<double>::infinity() : a.msBetween / a.msWithin;
  if (a.ssWithin == 0.0) a.note = "no variation within groups: F is infinite";
  a.p = fUpper(a.f, a.dfBetween, a.dfWithin);
  a.etaSquared = a.ssBetween / a.ssTotal;
  a.omegaSquared = (a.ssBetween - a.dfBetween * a.msWithin) / (a.ssTotal + a.msWithin);
  return a;
}

}  // namespace

Result<OneWayAnova> oneWayAnova(std::span<const std::vector<double>> groups) {
  if (auto ok = checkGroups(groups); !ok) return std::unexpected(ok.error());
  // Squares of values beyond ~1e154 overflow and below ~1e-154 underflow: work on the values
  // times 2^-e (exact), where F, p and the effect sizes are the same, and scale the sums back.
  const int e = magnitudeExponent(groups);
  auto a = oneWayScaled(scaledByPowerOfTwo(groups, e));
  if (!a) return a;
  for (double* ss : {&a->ssBetween, &a->ssWithin, &a->ssTotal, &a->msBetween, &a->msWithin})
    *ss = std::ldexp(*ss, 2 * e);
  return a;
}

Result<WelchAnova> welchAnova(std::span<const std::vector<double>> input) {
  if (auto ok = checkGroups(input); !ok) return std::unexpected(ok.error());
  // Scale-free; on the values times 2^-e the variances neither overflow nor underflow.
  const auto scaled = scaledByPowerOfTwo(input, magnitudeExponent(input));
  const std::span<const std::vector<double>> groups = scaled;
  const double k = static_cast<double>(groups.size());
  std::vector<double> w(groups.size()), m(groups.size());
  double sumW = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double n = static_cast<double>(groups[g].size());
    if (groups[g].size() < 2)
      return makeError(
          ErrorCode::kBadInput,
          strf("Welch's ANOVA needs at least two values per group (group %zu has 1)", g + 1));
    m[g] = accurateMean(groups[g]);
    const double var = centredSumSquares(groups[g], m[g]) / (n - 1.0);
    if (var == 0.0)
      return makeError(
          ErrorCode::kBadInput,
          strf("Welch's ANOVA needs spread in every group (group %zu is constant)", g + 1));
    w[g] = n / var;
    sumW += w[g];
  }
  double weightedMean = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) weightedMean += w[g] * m[g];
  weightedMean /= sumW;
  double between = 0.0, lambda = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    between += w[g] * (m[g] - weightedMean) * (m[g] - weightedMean);
    const double r = 1.0 - w[g] / sumW;
    lambda += r * r / static_cast<double>(groups[g].size() - 1);
  }
  WelchAnova out;
  out.df1 = k - 1.0;
  out.f = (between / out.df1) / (1.0 + 2.0 * (k - 2.0) * lambda / (k * k - 1.0));
  out.df2 = (k * k - 1.0) / (3.0 * lambda);
  out.p = fUpper(out.f, out.df1, out.df2);
  return out;
}

Result<RepeatedMeasures> repeatedMeasuresAnova(std::span<const std::vector<double>> input,
                                               bool errorExactlyZero) {
  std::span<const std::vector<double>> data = input;
  RepeatedMeasures rm;
  rm.subjects = data.size();
  rm.conditions = data.empty() ? 0 : data[0].size();
  if (rm.subjects < 2)
    return makeError(ErrorCode::kBadInput, "repeated measures need at least two subjects");
  if (rm.conditions < 2)
    return makeError(ErrorCode::kBadInput, "repeated measures need at least two conditions");
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].size() != rm.conditions)
      return makeError(ErrorCode::kBadInput, strf("subject %zu has %zu conditions, expected %zu",
                                                  i + 1, data[i].size(), rm.conditions));
    for (double v : data[i])
      if (!std::isfinite(v))
        return makeError(ErrorCode::kBadInput, strf("subject %zu has a non-finite value", i + 1));
  }
  // As in oneWayAnova: sums of squares of the values times 2^-e, scaled back at the end.
  const int scaleExponent = magnitudeExponent(input);
  const auto scaled = scaledByPowerOfTwo(input, scaleExponent);
  data = scaled;
  const std::size_t n = rm.subjects, k = rm.conditions;
  const double grand = grandMean(data, n * k);
  std::vector<double> condMeans(k, 0.0), subjMeans(n);
  for (std::size_t c = 0; c < k; ++c) {
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = data[i][c];
    condMeans[c] = accurateMean(col);
  }
  for (std::size_t i = 0; i < n; ++i) subjMeans[i] = accurateMean(data[i]);
  for (std::size_t c = 0; c < k; ++c)
    rm.ssConditions += static_cast<double>(n) * (condMeans[c] - grand) * (condMeans[c] - grand);
  for (std::size_t i = 0; i < n; ++i)
    rm.ssSubjects += static_cast<double>(k) * (subjMeans[i] - grand) * (subjMeans[i] - grand);
  CompensatedSum ssError, ssTotal;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < k; ++c) {
      const double e = data[i][c] - subjMeans[i] - condMeans[c] + grand;
      ssError.add(e * e);
      ssTotal.add((data[i][c] - grand) * (data[i][c] - grand));
    }
  // Exact input whose residuals all vanish has no error term; rounding residue is not one.
  rm.ssError = errorExactlyZero ? 0.0 : ssError.value();
  rm.ssTotal = ssTotal.value();
  rm.dfConditions = static_cast<double>(k - 1);
  rm.dfError = static_cast<double>((n - 1) * (k - 1));
  rm.msConditions = rm.ssConditions / rm.dfConditions;
  rm.msError = rm.ssError / rm.dfError;
  rm.partialEtaSquared = rm.ssConditions / (rm.ssConditions + rm.ssError);
  rm.generalizedEtaSquared = rm.ssConditions / (rm.ssConditions + rm.ssSubjects + rm.ssError);
  auto contrasts = contrastCovariance(data, condMeans);
  if (errorExactlyZero)  // the contrast scores are exactly zero too: sphericity is undefined
    for (auto& row : contrasts) std::fill(row.begin(), row.end(), 0.0);
  sphericity(contrasts, n, rm);
  auto unscaled = [&] {
    for (double* ss : {&rm.ssConditions, &rm.ssSubjects, &rm.ssError, &rm.ssTotal, &rm.msConditions,
                       &rm.msError})
      *ss = std::ldexp(*ss, 2 * scaleExponent);
    return rm;
  };
  if (rm.ssError == 0.0 && rm.ssConditions == 0.0) {
    rm.f = kNaN;
    rm.p = rm.pGG = rm.pHF = {kNaN, 0.0};
    rm.note += "no variation between conditions or in the error term: F is undefined (NaN)";
    return unscaled();
  }
  rm.f = rm.ssError == 0.0 ? std::numeric_limits<double>::infinity() : rm.msConditions / rm.msError;
  if (rm.ssError == 0.0) rm.note += "the error term is zero: F is infinite";
  rm.p = fUpper(rm.f, rm.dfConditions, rm.dfError);
  auto corrected = [&](double eps) {
    return std::isnan(eps) ? PValue{rm.p} : fUpper(rm.f, eps * rm.dfConditions, eps * rm.dfError);
  };
  rm.pGG = corrected(rm.epsilonGG);
  rm.pHF = corrected(rm.epsilonHF);
  return unscaled();
}

}  // namespace dc::study
