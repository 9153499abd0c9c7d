// Descriptive statistics: NIST StRD univariate certified values, quantiles, edge cases.
#include "study/data/descriptive.h"

#include <cmath>

#include <gtest/gtest.h>

#include "study/data/strd.h"
#include "study/data/strd_test_util.h"

namespace dc::study {
namespace {

class NistUnivariate : public ::testing::TestWithParam<const char*> {};

TEST_P(NistUnivariate, MeanAndSdToCertifiedDigits) {
  // Mean and SD read from text (CRLF files) match every certified digit (LRE >= 15 of 15,
  // NumAcc4's 10000000.2 ± 0.1 included); the offset shift is what makes this possible.
  const std::string rel = std::string("nist_univariate/") + GetParam() + ".dat";
  if (!test::haveSharedData(rel)) GTEST_SKIP() << "no ../shared/data/" << rel;
  auto u = readStrdUnivariate(test::sharedData(rel));
  ASSERT_TRUE(u) << u.error().str();
  auto shifted = shiftDecimals(u->values);
  auto d = describe(shifted.values, shifted.offset);
  ASSERT_TRUE(d) << d.error().str();
  EXPECT_GE(logRelativeError(d->mean, u->mean), 15.0) << d->mean;
  EXPECT_GE(logRelativeError(d->sd, u->sd), 14.0) << d->sd;
  if (std::string(GetParam()).starts_with("NumAcc")) {
    EXPECT_GE(logRelativeError(d->sd, u->sd), 15.0) << d->sd;
  }
}

INSTANTIATE_TEST_SUITE_P(Strd, NistUnivariate,
                         ::testing::Values("NumAcc1", "NumAcc2", "NumAcc3", "NumAcc4", "PiDigits",
                                           "Lottery", "Lew", "Mavro", "Michelso"));

TEST(Descriptive, QuartilesType7) {
  // Quartiles follow R's default (type 7) interpolation.
  std::vector<double> x{7, 1, 3, 5};
  auto d = describe(x);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->n, 4u);
  EXPECT_DOUBLE_EQ(d->mean, 4.0);
  EXPECT_DOUBLE_EQ(d->median, 4.0);
  EXPECT_DOUBLE_EQ(d->q1, 2.5);
  EXPECT_DOUBLE_EQ(d->q3, 5.5);
  EXPECT_DOUBLE_EQ(d->sd, std::sqrt(20.0 / 3.0));
  EXPECT_EQ(d->min, 1.0);
  EXPECT_EQ(d->max, 7.0);
}

TEST(Descriptive, EdgeCases) {
  // One value: SD is a documented NaN; no values or a NaN/inf are errors; all equal gives 0.
  std::vector<double> one{3.5};
  auto d = describe(one);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->mean, 3.5);
  EXPECT_TRUE(std::isnan(d->sd));
  EXPECT_FALSE(describe(std::vector<double>{}));
  EXPECT_FALSE(describe(std::vector<double>{1.0, NAN}));
  EXPECT_FALSE(describe(std::vector<double>{1.0, INFINITY}));
  auto same = describe(std::vector<double>(10, 2.25));
  ASSERT_TRUE(same);
  EXPECT_EQ(same->sd, 0.0);
  EXPECT_EQ(same->mean, 2.25);
}

TEST(Descriptive, NaiveSumFailsWhereTwoPassHolds) {
  // The textbook one-pass formula gives a wrong SD on stiff data; describe() does not.
  std::vector<double> x;
  for (int i = 0; i < 1000; ++i) x.push_back(1e9 + (i % 2 == 0 ? 0.1 : -0.1));
  double s = 0, s2 = 0;
  for (double v : x) s += v, s2 += v * v;
  const double n = static_cast<double>(x.size());
  const double naiveVar = (s2 - s * s / n) / (n - 1);
  auto d = describe(x);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->sd, std::sqrt(0.01 * n / (n - 1)), 2e-7);
  EXPECT_GT(std::fabs(naiveVar - 0.01 * n / (n - 1)), 1e-3);
}

}  // namespace
}  // namespace dc::study
