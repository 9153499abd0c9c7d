// Post-hoc tests and the studentized range distribution behind Tukey's HSD.
#include "study/data/posthoc.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "study/data/studentized_range.h"

namespace dc::study {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct TableEntry {
  double alpha;
  int k;
  double df;
  double q;  // published critical value (Harter 1960; Montgomery, Table VIII), 3 decimals
};

TEST(StudentizedRange, PublishedCriticalValues) {
  // The quantile reproduces published q tables to their 3 decimals, finite and infinite df.
  const TableEntry table[] = {
      {0.05, 2, 10, 3.151},   {0.05, 3, 10, 3.877},   {0.05, 5, 10, 4.654},
      {0.05, 3, 20, 3.578},   {0.05, 4, 60, 3.737},   {0.05, 10, 10, 5.598},
      {0.05, 3, 5, 4.602},    {0.01, 3, 10, 5.270},   {0.01, 2, 10, 4.482},
      {0.05, 2, kInf, 2.772}, {0.05, 3, kInf, 3.314}, {0.05, 10, kInf, 4.474},
      {0.05, 20, kInf, 5.012}};
  for (const auto& e : table) {
    const double q = studentizedRangeUpperQuantile(e.alpha, e.k, e.df);
    EXPECT_NEAR(q, e.q, 6e-4) << "alpha " << e.alpha << " k " << e.k << " df " << e.df;
    // And the tail probability at the tabled value is the table's alpha.
    EXPECT_NEAR(studentizedRangeSf(e.q, e.k, e.df), e.alpha, 2e-4 * e.alpha / 0.01);
  }
}

TEST(StudentizedRange, TwoGroupsIsScaledT) {
  // For k = 2, Q = sqrt(2)·|T|: P(Q > q) equals the two-sided t tail at q/sqrt(2).
  // t(10) at 2.228138852 has two-sided p = 0.05.
  EXPECT_NEAR(studentizedRangeSf(2.228138851986 * std::sqrt(2.0), 2, 10), 0.05, 1e-11);
  // Normal limit: P(|Z| > 1.959963984540) = 0.05.
  EXPECT_NEAR(studentizedRangeSf(1.959963984540 * std::sqrt(2.0), 2, kInf), 0.05, 1e-11);
}

TEST(StudentizedRange, TailsAndArguments) {
  // Complements stay accurate far in the tail, cdf + sf = 1, and bad arguments give NaN.
  const double far = studentizedRangeSf(50.0, 3, 30);
  EXPECT_GT(far, 0.0);
  EXPECT_LT(far, 1e-20);
  EXPECT_NEAR(studentizedRangeCdf(3.5, 4, 12) + studentizedRangeSf(3.5, 4, 12), 1.0, 1e-14);
  EXPECT_EQ(studentizedRangeSf(0.0, 3, 10), 1.0);
  EXPECT_EQ(studentizedRangeCdf(kInf, 3, 10), 1.0);
  EXPECT_TRUE(std::isnan(studentizedRangeSf(1.0, 1, 10)));
  EXPECT_TRUE(std::isnan(studentizedRangeSf(1.0, 3, 0.5)));
  EXPECT_TRUE(std::isnan(studentizedRangeSf(NAN, 3, 10)));
  // Very large df approach the df = inf limit smoothly.
  EXPECT_NEAR(studentizedRangeSf(3.314, 3, 1e7), studentizedRangeSf(3.314, 3, kInf), 1e-7);
}

TEST(Tukey, ThreeGroupsAgainstScaledMeans) {
  // q is |Δmean| / sqrt(MS_w/2·(1/n_a + 1/n_b)); p and the CI come from the range distribution.
  std::vector<std::vector<double>> g{{1, 2, 3, 4}, {3, 4, 5, 6}, {6, 7, 8, 9}};
  auto t = tukeyHsd(g);
  ASSERT_TRUE(t) << t.error().str();
  ASSERT_EQ(t->size(), 3u);
  const double ms = 5.0 / 3.0;  // each group SS = 5, df_w = 9
  const auto& c02 = (*t)[1];
  EXPECT_EQ(c02.a, 0u);
  EXPECT_EQ(c02.b, 2u);
  EXPECT_DOUBLE_EQ(c02.diff, -5.0);
  EXPECT_NEAR(c02.statistic, 5.0 / std::sqrt(ms / 4.0), 1e-12);
  EXPECT_NEAR(c02.p.p, studentizedRangeSf(c02.statistic, 3, 9), 1e-15);
  EXPECT_LT(c02.ciHigh, 0.0);     // significant: CI excludes 0
  EXPECT_LT((*t)[0].ciLow, 0.0);  // groups 0 and 1 overlap
  EXPECT_GT((*t)[0].ciHigh, 0.0);
  EXPECT_FALSE(tukeyHsd(std::vector<std::vector<double>>{{1, 2}}));
}

TEST(Tukey, ZeroWithinGroupVarianceIsInfiniteQ) {
  // Constant groups with different means: q = +inf and p = 0 (below the floor, like F = inf);
  // two constant groups with the same mean: q = NaN (0/0); the CI collapses onto diff.
  std::vector<std::vector<double>> g{{2, 2, 2}, {5, 5, 5}, {5, 5}};
  auto t = tukeyHsd(g);
  ASSERT_TRUE(t) << t.error().str();
  ASSERT_EQ(t->size(), 3u);
  const auto& c01 = (*t)[0];
  EXPECT_EQ(c01.statistic, kInf);
  EXPECT_EQ(c01.p.p, 0.0);
  EXPECT_TRUE(c01.p.belowFloor());
  EXPECT_EQ(c01.pAdjusted.p, 0.0);
  EXPECT_EQ(c01.diff, -3.0);
  EXPECT_EQ(c01.ciLow, -3.0);
  EXPECT_EQ(c01.ciHigh, -3.0);
  const auto& c12 = (*t)[2];
  EXPECT_TRUE(std::isnan(c12.statistic));
  EXPECT_TRUE(std::isnan(c12.p.p));
}

TEST(Tukey, ScaleFreeAtAnyMagnitude) {
  // Values times 10^±300 give the same q and p (relative 1e-12) and diff scaled alike.
  const std::vector<std::vector<double>> g{{1.1, 2.3, 1.9, 2.8}, {3.2, 2.9, 4.1}, {1.5, 0.7, 1.2}};
  auto ref = tukeyHsd(g);
  ASSERT_TRUE(ref);
  for (double scale : {1e300, 1e-300, 1e155, 1e-160}) {
    auto s = g;
    for (auto& v : s)
      for (double& x : v) x *= scale;
    auto t = tukeyHsd(s);
    ASSERT_TRUE(t) << scale;
    for (std::size_t i = 0; i < t->size(); ++i) {
      EXPECT_NEAR((*t)[i].statistic, (*ref)[i].statistic, 1e-12 * (*ref)[i].statistic) << scale;
      EXPECT_NEAR((*t)[i].p.p, (*ref)[i].p.p, 1e-12 * (*ref)[i].p.p) << scale;
      EXPECT_NEAR((*t)[i].diff / scale, (*ref)[i].diff, 1e-12 * std::fabs((*ref)[i].diff));
    }
  }
}

TEST(PostHoc, HolmAndBonferroni) {
  // Bonferroni multiplies by m; Holm steps down and stays monotone; both cap at 1.
  std::vector<PairComparison> p(3);
  p[0].p = {0.01, 0};
  p[1].p = {0.04, 0};
  p[2].p = {0.03, 0};
  adjustPValues(p, Adjustment::kBonferroni);
  EXPECT_DOUBLE_EQ(p[0].pAdjusted.p, 0.03);
  EXPECT_DOUBLE_EQ(p[1].pAdjusted.p, 0.12);
  adjustPValues(p, Adjustment::kHolm);
  EXPECT_DOUBLE_EQ(p[0].pAdjusted.p, 0.03);  // 3 × 0.01
  EXPECT_DOUBLE_EQ(p[2].pAdjusted.p, 0.06);  // 2 × 0.03
  EXPECT_DOUBLE_EQ(p[1].pAdjusted.p, 0.06);  // max(1 × 0.04, 0.06)
  std::vector<PairComparison> big(2);
  big[0].p = {0.7, 0};
  big[1].p = {0.9, 0};
  adjustPValues(big, Adjustment::kBonferroni);
  EXPECT_EQ(big[0].pAdjusted.p, 1.0);
}

TEST(PostHoc, PairedTTests) {
  // Paired t for each condition pair; constant differences give ±inf t and a p bound.
  std::vector<std::vector<double>> d{{1, 2, 3}, {2, 3, 5}, {3, 4, 4}, {4, 5, 9}};
  auto t = pairedTTests(d, Adjustment::kHolm);
  ASSERT_TRUE(t) << t.error().str();
  ASSERT_EQ(t->size(), 3u);
  EXPECT_EQ((*t)[0].diff, -1.0);  // condition 0 − 1 is always −1
  EXPECT_TRUE(std::isinf((*t)[0].statistic));
  EXPECT_TRUE((*t)[0].p.belowFloor());
  EXPECT_TRUE(std::isfinite((*t)[1].statistic));
  EXPECT_GE((*t)[1].pAdjusted.p, (*t)[1].p.p);
  EXPECT_FALSE(pairedTTests(std::vector<std::vector<double>>{{1, 2}}, Adjustment::kHolm));
}

TEST(PostHoc, PooledTTests) {
  // Pooled-SD t-tests use MS_within and its df for every pair.
  std::vector<std::vector<double>> g{{1, 2, 3}, {2, 3, 4}, {7, 8, 9}};
  auto t = pooledTTests(g, Adjustment::kBonferroni);
  ASSERT_TRUE(t);
  EXPECT_EQ((*t)[0].df, 6.0);
  EXPECT_NEAR((*t)[0].statistic, -1.0 / std::sqrt(1.0 * (2.0 / 3.0)), 1e-12);
  EXPECT_NEAR((*t)[0].pAdjusted.p, std::min(1.0, 3 * (*t)[0].p.p), 1e-15);
}

}  // namespace
}  // namespace dc::study
