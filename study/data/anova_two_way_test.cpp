#include "study/data/anova_two_way.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "study/data/anova.h"

namespace dc::study {
namespace {

using Matrix = std::vector<std::vector<double>>;

// 7 subjects × (A: 2 levels) × (B: 3 levels), cell index a * 3 + b.
const Matrix kData = {{12.1, 14.3, 15.2, 11.0, 13.9, 18.4}, {10.4, 13.1, 13.8, 10.2, 12.5, 15.9},
                      {13.3, 15.0, 17.9, 12.4, 14.1, 19.6}, {9.8, 12.2, 12.0, 9.1, 12.8, 14.0},
                      {11.5, 13.9, 16.6, 11.8, 13.0, 17.7}, {12.9, 14.8, 15.1, 12.0, 15.2, 18.9},
                      {10.9, 12.7, 14.4, 10.0, 11.9, 16.3}};

void expectRel(double actual, double expected, double tol, const char* what) {
  EXPECT_NEAR(actual, expected, tol * std::fabs(expected)) << what;
}

// The sums of squares, F, p, epsilons and corrected p of kData equal an independent
// computation from cell and marginal means, with the epsilons from the eigenvalues of the
// double-centred covariance (numpy 1.24 and scipy 1.10: see the values below).
TEST(TwoWayRepeatedMeasures, MatchesTheClassicalComputationFromMeans) {
  const auto r = twoWayRepeatedMeasures(kData, 2, 3);
  ASSERT_TRUE(r) << r.error().str();
  constexpr double kTol = 1e-10;
  expectRel(r->ssSubjects, 64.22333333333336, kTol, "SS subjects");
  expectRel(r->ssTotal, 265.1533333333333, kTol, "SS total");
  const WithinEffect &a = r->effects[0], &b = r->effects[1], &ab = r->effects[2];
  expectRel(a.ss, 1.8438095238095262, kTol, "SS A");
  expectRel(a.ssError, 1.3861904761904704, kTol, "SS A x S");
  expectRel(a.f, 7.9807626245276975, kTol, "F A");
  expectRel(a.p.p, 0.030154295532776106, 1e-9, "p A");
  EXPECT_EQ(a.df, 1.0);
  EXPECT_EQ(a.dfError, 6.0);
  EXPECT_FALSE(a.sphericity.applicable);
  EXPECT_EQ(a.sphericity.epsilonGG, 1.0);
  expectRel(a.generalizedEtaSquared, 0.023053931433606796, kTol, "ges A");
  expectRel(b.ss, 167.32190476190453, kTol, "SS B");
  expectRel(b.ssError, 9.428095238095231, kTol, "SS B x S");
  expectRel(b.f, 106.48295368452946, kTol, "F B");
  expectRel(b.p.p, 2.303494770530085e-08, 1e-9, "p B");
  EXPECT_TRUE(b.sphericity.applicable);
  expectRel(b.sphericity.epsilonGG, 0.5239512220463406, kTol, "GG B");
  expectRel(b.pGG.p, 3.343100825202262e-05, 1e-9, "p GG B");
  expectRel(b.sphericity.epsilonHF, 0.5386926497726514, kTol, "HF B");
  expectRel(b.pHF.p, 2.6626043616884812e-05, 1e-9, "p HF B");
  expectRel(b.generalizedEtaSquared, 0.6816772656550089, kTol, "ges B");
  expectRel(ab.ss, 17.85333333333332, kTol, "SS AB");
  expectRel(ab.ssError, 3.0966666666668523, 1e-9, "SS AB x S");
  expectRel(ab.f, 34.592034445638376, 1e-9, "F AB");
  expectRel(ab.p.p, 1.0429478468074209e-05, 1e-8, "p AB");
  expectRel(ab.sphericity.epsilonGG, 0.7037968156716612, kTol, "GG AB");
  expectRel(ab.pGG.p, 0.00015965267538700046, 1e-8, "p GG AB");
  expectRel(ab.sphericity.epsilonHF, 0.8550153001486647, kTol, "HF AB");
  expectRel(ab.pHF.p, 3.947751902357582e-05, 1e-8, "p HF AB");
  EXPECT_EQ(ab.df, 2.0);
  EXPECT_EQ(ab.dfError, 12.0);
  // The decomposition is complete.
  double sum = r->ssSubjects;
  for (const WithinEffect& w : r->effects) sum += w.ss + w.ssError;
  expectRel(sum, r->ssTotal, 1e-12, "SS decomposition");
}

Matrix randomDesign(std::size_t n, std::size_t cells, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Matrix m(n, std::vector<double>(cells));
  for (std::size_t i = 0; i < n; ++i) {
    const double subject = 3.0 * noise(rng);
    for (std::size_t k = 0; k < cells; ++k)
      m[i][k] = 10.0 + subject + 0.4 * static_cast<double>(k % 3) + noise(rng);
  }
  return m;
}

// A main effect is the one-factor repeated-measures ANOVA of the subject means over the
// other factor (same F, p and epsilons); in a 2 × k design the interaction is the one-factor
// ANOVA of the differences between the two levels of A. Checked on random designs.
TEST(TwoWayRepeatedMeasures, EffectsEqualOneFactorAnalysesOfDerivedData) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const std::size_t n = 5 + seed % 7, la = seed % 2 == 0 ? 2 : 3, lb = 3 + seed % 3;
    const Matrix y = randomDesign(n, la * lb, seed);
    const auto r = twoWayRepeatedMeasures(y, la, lb);
    ASSERT_TRUE(r) << r.error().str();
    Matrix overB(n, std::vector<double>(la, 0.0)), overA(n, std::vector<double>(lb, 0.0));
    Matrix diff(n, std::vector<double>(lb));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t a = 0; a < la; ++a)
        for (std::size_t b = 0; b < lb; ++b) {
          overB[i][a] += y[i][a * lb + b] / static_cast<double>(lb);
          overA[i][b] += y[i][a * lb + b] / static_cast<double>(la);
          if (a == 1) diff[i][b] = y[i][lb + b] - y[i][b];
        }
    auto same = [&](const WithinEffect& w, const Matrix& derived, const char* what) {
      const auto one = repeatedMeasuresAnova(derived);
      ASSERT_TRUE(one) << one.error().str();
      expectRel(w.f, one->f, 1e-10, what);
      expectRel(w.p.p, one->p.p, 1e-9, what);
      expectRel(w.sphericity.epsilonGG, one->epsilonGG, 1e-10, what);
      expectRel(w.sphericity.epsilonHF, one->epsilonHF, 1e-10, what);
      if (w.sphericity.applicable) {
        expectRel(w.sphericity.mauchlyW, one->mauchlyW, 1e-9, what);
        expectRel(w.sphericity.mauchlyP.p, one->mauchlyP.p, 1e-8, what);
      }
    };
    same(r->effects[0], overB, "A");
    same(r->effects[1], overA, "B");
    if (la == 2) same(r->effects[2], diff, "A x B");
  }
}

// Scaling every value by 2^±k or by 1e155 / 1e-160 scales the sums of squares and leaves F,
// p and the epsilons as they were (no overflow or underflow of the squares).
TEST(TwoWayRepeatedMeasures, AnyScaleGivesTheSameTests) {
  const auto base = twoWayRepeatedMeasures(kData, 2, 3);
  ASSERT_TRUE(base);
  for (const double scale : {1e155, 1e-160, 1e300, 1e-300}) {
    Matrix y = kData;
    for (auto& row : y)
      for (double& v : row) v *= scale;
    const auto r = twoWayRepeatedMeasures(y, 2, 3);
    ASSERT_TRUE(r) << r.error().str();
    for (std::size_t e = 0; e < 3; ++e) {
      expectRel(r->effects[e].f, base->effects[e].f, 1e-12, "F");
      expectRel(r->effects[e].sphericity.epsilonGG, base->effects[e].sphericity.epsilonGG, 1e-12,
                "GG");
      if (std::isfinite(scale * scale))
        expectRel(r->effects[e].ss, base->effects[e].ss * scale * scale, 1e-12, "SS");
    }
  }
}

// Data without noise (every value subject + cell effect, exact in binary) has zero error
// terms: F is +inf with p = 0; equal values make F undefined (NaN), never a ratio of residue.
TEST(TwoWayRepeatedMeasures, ZeroErrorTermsAreInfiniteOrUndefined) {
  Matrix additive(4, std::vector<double>(6));
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t k = 0; k < 6; ++k)
      additive[i][k] = static_cast<double>(i) * 8.0 + static_cast<double>(k / 3) * 2.0 +
                       static_cast<double>(k % 3) * 0.5;
  const auto r = twoWayRepeatedMeasures(additive, 2, 3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->effects[0].f, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r->effects[0].p.p, 0.0);
  EXPECT_EQ(r->effects[1].f, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(r->effects[2].f));  // no interaction and no error
  const Matrix flat(3, std::vector<double>(4, 7.25));
  const auto f = twoWayRepeatedMeasures(flat, 2, 2);
  ASSERT_TRUE(f);
  for (const WithinEffect& w : f->effects) EXPECT_TRUE(std::isnan(w.f));
}

// Designs the test cannot run on are errors saying why.
TEST(TwoWayRepeatedMeasures, RefusesDesignsItCannotTest) {
  EXPECT_FALSE(twoWayRepeatedMeasures(Matrix(1, std::vector<double>(4, 1.0)), 2, 2));
  EXPECT_FALSE(twoWayRepeatedMeasures(Matrix(3, std::vector<double>(3, 1.0)), 1, 3));
  Matrix ragged = kData;
  ragged[2].pop_back();
  const auto r = twoWayRepeatedMeasures(ragged, 2, 3);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("subject 3"), std::string::npos);
  Matrix nan = kData;
  nan[1][4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(twoWayRepeatedMeasures(nan, 2, 3));
}

}  // namespace
}  // namespace dc::study
