// ANOVA: NIST StRD certified values, Welch, repeated measures, and the degenerate cases.
#include "study/data/anova.h"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "study/data/strd.h"
#include "study/data/strd_test_util.h"

namespace dc::study {
namespace {

class NistAnova : public ::testing::TestWithParam<const char*> {};

TEST_P(NistAnova, CertifiedValuesFromText) {
  // Read from text, every set's F has at least 10 correct digits (LRE), and so do the sums
  // of squares, R² and the residual SD — SmLs07–09 (13 constant digits) included.
  const std::string rel = std::string("nist_anova/") + GetParam() + ".dat";
  if (!test::haveSharedData(rel)) GTEST_SKIP() << "no ../shared/data/" << rel;
  auto a = readStrdAnova(test::sharedData(rel));
  ASSERT_TRUE(a) << a.error().str();
  auto r = oneWayAnova(groupValues(*a));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_EQ(r->dfBetween, a->dfBetween);
  EXPECT_EQ(r->dfWithin, a->dfWithin);
  EXPECT_GE(logRelativeError(r->f, a->f), 10.0) << r->f;
  EXPECT_GE(logRelativeError(r->ssBetween, a->ssBetween), 10.0);
  EXPECT_GE(logRelativeError(r->ssWithin, a->ssWithin), 10.0);
  EXPECT_GE(logRelativeError(r->msWithin, a->msWithin), 10.0);
  EXPECT_GE(logRelativeError(r->etaSquared, a->rSquared), 10.0);
  EXPECT_GE(logRelativeError(std::sqrt(r->msWithin), a->residualSd), 10.0);
}

INSTANTIATE_TEST_SUITE_P(Strd, NistAnova,
                         ::testing::Values("SiRstv", "SmLs01", "SmLs02", "SmLs03", "SmLs04",
                                           "SmLs05", "SmLs06", "SmLs07", "SmLs08", "SmLs09",
                                           "AtmWtAg"));

TEST(NistAnovaNaive, ConvertingFirstLosesDigitsOnStiffSets) {
  // The contrast that justifies the exact offset: rounding 1000000000000.4 to double first
  // leaves SmLs09's F with only a few correct digits.
  const std::string rel = "nist_anova/SmLs09.dat";
  if (!test::haveSharedData(rel)) GTEST_SKIP() << "no ../shared/data/" << rel;
  auto a = readStrdAnova(test::sharedData(rel));
  ASSERT_TRUE(a);
  auto naive = oneWayAnova(groupValues(*a, false));
  ASSERT_TRUE(naive);
  EXPECT_LT(logRelativeError(naive->f, a->f), 6.0);
}

TEST(OneWay, SmallExampleByHand) {
  // Groups {1,2,3}, {4,5,6}: SS_b = 13.5, SS_w = 4, F = 13.5, p = P(F(1,4) > 13.5).
  std::vector<std::vector<double>> g{{1, 2, 3}, {4, 5, 6}};
  auto r = oneWayAnova(g);
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->ssBetween, 13.5);
  EXPECT_DOUBLE_EQ(r->ssWithin, 4.0);
  EXPECT_DOUBLE_EQ(r->f, 13.5);
  EXPECT_NEAR(r->p.p, 0.021311641128756, 1e-13);  // = two-sided t(4) p of t = sqrt(13.5)
  EXPECT_DOUBLE_EQ(r->etaSquared, 13.5 / 17.5);
}

TEST(OneWay, DegenerateInputs) {
  // A single group, empty groups, NaN/inf and all-singleton groups are errors; all-equal
  // values give a documented NaN; zero within-group spread gives F = inf and a p bound.
  EXPECT_FALSE(oneWayAnova(std::vector<std::vector<double>>{{1, 2, 3}}));
  EXPECT_FALSE(oneWayAnova(std::vector<std::vector<double>>{{1, 2}, {}}));
  EXPECT_FALSE(oneWayAnova(std::vector<std::vector<double>>{{1, NAN}, {2, 3}}));
  EXPECT_FALSE(oneWayAnova(std::vector<std::vector<double>>{{1, 2}, {INFINITY, 3}}));
  auto singletons = oneWayAnova(std::vector<std::vector<double>>{{1}, {2}, {3}});
  ASSERT_FALSE(singletons);
  EXPECT_NE(singletons.error().message.find("single value"), std::string::npos);
  auto equal = oneWayAnova(std::vector<std::vector<double>>{{2, 2}, {2, 2, 2}});
  ASSERT_TRUE(equal);
  EXPECT_TRUE(std::isnan(equal->f));
  EXPECT_TRUE(std::isnan(equal->p.p));
  EXPECT_FALSE(equal->note.empty());
  // 0.1 is inexact in binary: the sums leave no rounding residue that could pose as an F.
  auto tenths = oneWayAnova(std::vector<std::vector<double>>{{0.1, 0.1, 0.1}, {0.1, 0.1}});
  ASSERT_TRUE(tenths);
  EXPECT_TRUE(std::isnan(tenths->f));
  auto flat = oneWayAnova(std::vector<std::vector<double>>{{1, 1}, {2, 2}});
  ASSERT_TRUE(flat);
  EXPECT_TRUE(std::isinf(flat->f));
  EXPECT_TRUE(flat->p.belowFloor());
  EXPECT_EQ(flat->p.bound, kPFloor);
}

TEST(OneWay, SizeOneGroupBesideOthers) {
  // A group of one value contributes to SS_between and no within df; the test still runs.
  auto r = oneWayAnova(std::vector<std::vector<double>>{{5}, {1, 2, 3}, {4, 6}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->dfWithin, 3.0);
  EXPECT_TRUE(std::isfinite(r->f));
}

TEST(OneWay, HugeFReportsBoundNotZero) {
  // An F so large that p underflows double is reported as p < 1e-300, not a silent 0.
  std::vector<std::vector<double>> g(3);
  for (int i = 0; i < 200; ++i) {
    const double e = 1e-9 * ((i % 7) - 3);
    g[0].push_back(0.0 + e);
    g[1].push_back(1.0 + e);
    g[2].push_back(2.0 + e);
  }
  auto r = oneWayAnova(g);
  ASSERT_TRUE(r);
  EXPECT_GT(r->f, 1e15);
  EXPECT_TRUE(r->p.belowFloor());
  EXPECT_EQ(r->p.p, 0.0);
  EXPECT_EQ(r->p.bound, kPFloor);
}

TEST(OneWay, MillionValuesMatchQuadReference) {
  // 10^6 trials in three groups: F agrees with a 113-bit (__float128) two-pass reference to
  // 1e-13 (an 80-bit long double reference is itself off by ~1e-11 here).
  __extension__ typedef __float128 Quad;
  std::vector<std::vector<double>> g(3);
  unsigned state = 12345;
  auto next = [&] {  // LCG: deterministic, no <random> distribution differences
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0;
  };
  for (int i = 0; i < 1000000; ++i) g[i % 3].push_back(40.0 + 0.01 * (i % 3) + next());
  Quad grand = 0, m[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    for (double v : g[k]) m[k] += v, grand += v;
    m[k] /= static_cast<Quad>(g[k].size());
  }
  grand /= 1000000;
  Quad ssb = 0, ssw = 0;
  for (int k = 0; k < 3; ++k) {
    ssb += static_cast<Quad>(g[k].size()) * (m[k] - grand) * (m[k] - grand);
    for (double v : g[k]) ssw += (v - m[k]) * (v - m[k]);
  }
  const double ref = static_cast<double>((ssb / 2) / (ssw / 999997));
  auto r = oneWayAnova(g);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->f, ref, 1e-13 * ref);
  EXPECT_EQ(r->dfWithin, 999997.0);
  EXPECT_GT(r->p.p, 0.0);
}

TEST(Welch, TwoGroupsEqualWelchTSquared) {
  // With two groups Welch's F is the square of Welch's t and df2 the Welch–Satterthwaite df.
  std::vector<std::vector<double>> g{{1.1, 2.3, 2.9, 4.2}, {3.5, 5.1, 7.7, 8.0, 9.9, 4.4}};
  auto w = welchAnova(g);
  ASSERT_TRUE(w);
  auto stats = [](const std::vector<double>& x) {
    double m = 0;
    for (double v : x) m += v;
    m /= static_cast<double>(x.size());
    double ss = 0;
    for (double v : x) ss += (v - m) * (v - m);
    return std::pair{m, ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size())};
  };
  auto [m1, v1] = stats(g[0]);
  auto [m2, v2] = stats(g[1]);
  const double t = (m1 - m2) / std::sqrt(v1 + v2);
  const double df = (v1 + v2) * (v1 + v2) / (v1 * v1 / 3.0 + v2 * v2 / 5.0);
  EXPECT_NEAR(w->f, t * t, 1e-12 * t * t);
  EXPECT_NEAR(w->df2, df, 1e-12 * df);
  EXPECT_EQ(w->df1, 1.0);
}

TEST(Welch, DegenerateInputs) {
  // Welch needs n >= 2 and spread in every group.
  EXPECT_FALSE(welchAnova(std::vector<std::vector<double>>{{1}, {2, 3}}));
  EXPECT_FALSE(welchAnova(std::vector<std::vector<double>>{{1, 1}, {2, 3}}));
}

TEST(RepeatedMeasures, TwoConditionsEqualPairedTSquared) {
  // With two conditions the RM F is the paired t squared, epsilon is 1 and Mauchly is trivial.
  std::vector<std::vector<double>> d{{1, 2.5}, {2, 2.9}, {3, 4.8}, {4, 4.1}, {2.2, 3.0}};
  auto rm = repeatedMeasuresAnova(d);
  ASSERT_TRUE(rm) << rm.error().str();
  double md = 0;
  for (auto& r : d) md += r[1] - r[0];
  md /= 5.0;
  double ss = 0;
  for (auto& r : d) ss += (r[1] - r[0] - md) * (r[1] - r[0] - md);
  const double t = md / std::sqrt(ss / 4.0 / 5.0);
  EXPECT_NEAR(rm->f, t * t, 1e-12 * t * t);
  EXPECT_EQ(rm->dfConditions, 1.0);
  EXPECT_EQ(rm->dfError, 4.0);
  EXPECT_DOUBLE_EQ(rm->epsilonGG, 1.0);
  EXPECT_DOUBLE_EQ(rm->epsilonHF, 1.0);
  EXPECT_EQ(rm->mauchlyW, 1.0);
  EXPECT_TRUE(std::isnan(rm->mauchlyP.p));
  EXPECT_DOUBLE_EQ(rm->pGG.p, rm->p.p);
}

TEST(RepeatedMeasures, SphericityFromEigenvalues) {
  // GG epsilon and Mauchly's W equal their eigenvalue forms (Σλ)²/(pΣλ²) and Πλ/(Σλ/p)^p,
  // here for a 6 × 3 design whose contrast covariance is computed by hand below.
  std::vector<std::vector<double>> d{{10, 12, 15}, {8, 9, 14},   {11, 15, 14},
                                     {9, 11, 17},  {12, 12, 13}, {7, 10, 16}};
  auto rm = repeatedMeasuresAnova(d);
  ASSERT_TRUE(rm) << rm.error().str();
  // Orthonormal contrasts (1,−1,0)/√2 and (1,1,−2)/√6; T = cov of the contrast scores.
  std::vector<double> c1, c2;
  for (auto& r : d) {
    c1.push_back((r[0] - r[1]) / std::sqrt(2.0));
    c2.push_back((r[0] + r[1] - 2 * r[2]) / std::sqrt(6.0));
  }
  auto cov = [](const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
    ma /= a.size(), mb /= b.size();
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - ma) * (b[i] - mb);
    return s / (a.size() - 1.0);
  };
  const double t11 = cov(c1, c1), t22 = cov(c2, c2), t12 = cov(c1, c2);
  const double tr = t11 + t22, det = t11 * t22 - t12 * t12;
  const double l1 = tr / 2 + std::sqrt(tr * tr / 4 - det),
               l2 = tr / 2 - std::sqrt(tr * tr / 4 - det);
  EXPECT_NEAR(rm->epsilonGG, (l1 + l2) * (l1 + l2) / (2 * (l1 * l1 + l2 * l2)), 1e-12);
  EXPECT_NEAR(rm->mauchlyW, l1 * l2 / ((l1 + l2) / 2 * (l1 + l2) / 2), 1e-12);
  EXPECT_GE(rm->epsilonHF, rm->epsilonGG);
  EXPECT_LE(rm->epsilonHF, 1.0);
  EXPECT_GE(rm->epsilonGG, rm->epsilonLowerBound);
  EXPECT_GE(rm->pGG.p, rm->p.p);  // a smaller df can only raise p
  EXPECT_GE(rm->mauchlyP.p, 0.0);
  EXPECT_LE(rm->mauchlyP.p, 1.0);
  EXPECT_DOUBLE_EQ(rm->ssConditions + rm->ssSubjects + rm->ssError, rm->ssTotal);
  EXPECT_GT(rm->partialEtaSquared, rm->generalizedEtaSquared);
}

TEST(RepeatedMeasures, DegenerateInputs) {
  // Too few subjects or conditions, ragged rows and NaN are errors; constant data is a NaN F.
  EXPECT_FALSE(repeatedMeasuresAnova(std::vector<std::vector<double>>{{1, 2, 3}}));
  EXPECT_FALSE(repeatedMeasuresAnova(std::vector<std::vector<double>>{{1}, {2}}));
  EXPECT_FALSE(repeatedMeasuresAnova(std::vector<std::vector<double>>{{1, 2}, {2}}));
  EXPECT_FALSE(repeatedMeasuresAnova(std::vector<std::vector<double>>{{1, NAN}, {2, 3}}));
  auto flat = repeatedMeasuresAnova(std::vector<std::vector<double>>{{1, 1, 1}, {2, 2, 2}});
  ASSERT_TRUE(flat);
  EXPECT_TRUE(std::isnan(flat->f));
  EXPECT_FALSE(flat->note.empty());
  // Two subjects and three conditions: Mauchly's covariance is singular, reported, no p.
  auto few = repeatedMeasuresAnova(std::vector<std::vector<double>>{{1, 2, 4}, {2, 5, 3}});
  ASSERT_TRUE(few);
  EXPECT_TRUE(std::isnan(few->mauchlyP.p));
}

// Every value times `scale` (rounded once per value for a power of ten).
std::vector<std::vector<double>> scaled(std::vector<std::vector<double>> d, double scale) {
  for (auto& row : d)
    for (double& v : row) v *= scale;
  return d;
}

void expectRelative(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got, want, tol * std::fabs(want)) << what;
}

// Scale factors 2^k and 10^k, each with its name for the failure message.
std::vector<std::pair<std::string, double>> namedScales(std::initializer_list<int> twoPowers,
                                                        std::initializer_list<int> tenPowers) {
  std::vector<std::pair<std::string, double>> scales;
  for (int k : twoPowers) scales.emplace_back("2^" + std::to_string(k), std::ldexp(1.0, k));
  for (int k : tenPowers) scales.emplace_back("10^" + std::to_string(k), std::pow(10.0, k));
  return scales;
}

TEST(OneWay, ScaleFreeFromTenToTheMinus300ToThePlus300) {
  // Values times 2^k and 10^k, |k| up to 300 (and 2^±1000): F, p, eta² and omega² equal the
  // unscaled ones to 1e-12 relative; squares of 1e300 would overflow and of 1e-300 underflow.
  const std::vector<std::vector<double>> g{
      {1.1, 2.3, 1.9, 2.8}, {3.2, 2.9, 4.1}, {1.5, 0.7, 1.2, 2.2, 1.8}};
  auto ref = oneWayAnova(g);
  ASSERT_TRUE(ref);
  for (const auto& [name, scale] :
       namedScales({-1000, -300, -200, -160, -100, 100, 155, 200, 300, 1000},
                   {-300, -250, -200, -160, -155, -100, 100, 155, 200, 250, 300})) {
    auto a = oneWayAnova(scaled(g, scale));
    ASSERT_TRUE(a) << name;
    expectRelative(a->f, ref->f, 1e-12, name);
    expectRelative(a->p.p, ref->p.p, 1e-12, name);
    expectRelative(a->etaSquared, ref->etaSquared, 1e-12, name);
    expectRelative(a->omegaSquared, ref->omegaSquared, 1e-12, name);
    if (std::fabs(std::log2(scale)) < 480)  // the sums themselves are representable
      expectRelative(a->ssWithin / scale / scale, ref->ssWithin, 1e-12, name);
    auto w = welchAnova(scaled(g, scale));
    ASSERT_TRUE(w) << name;
    expectRelative(w->f, welchAnova(g)->f, 1e-12, name);
  }
}

TEST(RepeatedMeasures, ScaleFreeFromTenToTheMinus300ToThePlus300) {
  // The same for repeated measures: F, p, GG/HF epsilon and their p, and Mauchly's W.
  const std::vector<std::vector<double>> d{{10, 12, 15.5}, {8, 9.25, 14}, {11, 15, 14},
                                           {9, 11, 17},    {12, 12, 13},  {7, 10.5, 16}};
  auto ref = repeatedMeasuresAnova(d);
  ASSERT_TRUE(ref);
  for (const auto& [name, scale] :
       namedScales({-1000, -300, -160, 155, 300, 1000},
                   {-300, -250, -200, -160, -155, 155, 200, 250, 300})) {
    auto rm = repeatedMeasuresAnova(scaled(d, scale));
    ASSERT_TRUE(rm) << name;
    expectRelative(rm->f, ref->f, 1e-12, name);
    expectRelative(rm->p.p, ref->p.p, 1e-12, name);
    expectRelative(rm->epsilonGG, ref->epsilonGG, 1e-12, name);
    expectRelative(rm->epsilonHF, ref->epsilonHF, 1e-12, name);
    expectRelative(rm->pGG.p, ref->pGG.p, 1e-12, name);
    expectRelative(rm->mauchlyW, ref->mauchlyW, 1e-12, name);
    expectRelative(rm->partialEtaSquared, ref->partialEtaSquared, 1e-12, name);
  }
}

TEST(RepeatedMeasures, ExactlyZeroErrorGivesInfiniteF) {
  // When the caller knows the residuals vanish exactly, F = +inf and p = 0 (a bound), the
  // sphericity statistics are undefined, instead of a ratio of rounding residue.
  const std::vector<std::vector<double>> d{{0.1, 0.4, 0.75}, {0.25, 0.55, 0.9}, {0.7, 1.0, 1.35}};
  auto rm = repeatedMeasuresAnova(d, true);
  ASSERT_TRUE(rm);
  EXPECT_EQ(rm->ssError, 0.0);
  EXPECT_EQ(rm->f, std::numeric_limits<double>::infinity());
  EXPECT_EQ(rm->p.p, 0.0);
  EXPECT_TRUE(rm->p.belowFloor());
  EXPECT_EQ(rm->pGG.p, 0.0);
  EXPECT_TRUE(std::isnan(rm->epsilonGG));
  EXPECT_NE(rm->note.find("infinite"), std::string::npos);
}

}  // namespace
}  // namespace dc::study
