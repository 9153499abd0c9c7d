// Pearson correlation: values by hand, perfect correlation, and degenerate input.
#include "study/data/correlation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace dc::study {
namespace {

TEST(Pearson, SmallExample) {
  // r, t = r·sqrt(df/(1−r²)), df and the Fisher-z CI for a small sample.
  std::vector<double> x{1, 2, 3, 4, 5}, y{2, 1, 4, 3, 5};
  auto p = pearson(x, y);
  ASSERT_TRUE(p) << p.error().str();
  EXPECT_DOUBLE_EQ(p->r, 0.8);
  EXPECT_EQ(p->df, 3.0);
  EXPECT_NEAR(p->t, 0.8 * std::sqrt(3.0 / 0.36), 1e-14);
  EXPECT_NEAR(p->p.p, 0.10408803866182788, 1e-14);  // two-sided t(3)
  const double half = 1.959963984540054 / std::sqrt(2.0);
  EXPECT_NEAR(p->ciLow, std::tanh(std::atanh(0.8) - half), 1e-14);
  EXPECT_NEAR(p->ciHigh, std::tanh(std::atanh(0.8) + half), 1e-14);
  EXPECT_FALSE(p->significant());
}

TEST(Pearson, PerfectCorrelation) {
  // r = ±1 exactly: t is infinite, p reported as a bound, the CI collapses onto r.
  std::vector<double> x{1, 2, 3, 4}, up{3, 5, 7, 9}, down{8, 6, 4, 2};
  auto a = pearson(x, up);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->r, 1.0);
  EXPECT_TRUE(std::isinf(a->t));
  EXPECT_TRUE(a->p.belowFloor());
  EXPECT_EQ(a->ciLow, 1.0);
  EXPECT_TRUE(a->significant());
  auto b = pearson(x, down);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->r, -1.0);
  EXPECT_LT(b->t, 0.0);
}

TEST(Pearson, DegenerateInputs) {
  // n < 3, unequal lengths, a constant variable and NaN/inf are errors; n = 3 has no CI.
  std::vector<double> two{1, 2}, three{1, 2, 3};
  EXPECT_FALSE(pearson(two, two));
  EXPECT_FALSE(pearson(three, two));
  EXPECT_FALSE(pearson(three, std::vector<double>{4, 4, 4}));
  EXPECT_FALSE(pearson(three, std::vector<double>{1, NAN, 2}));
  EXPECT_FALSE(pearson(three, std::vector<double>{1, INFINITY, 2}));
  auto p = pearson(three, std::vector<double>{1, 3, 2});
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->r, 0.5);
  EXPECT_TRUE(std::isnan(p->ciLow));
}

TEST(Pearson, StiffAndScaledDataKeepR) {
  // r is invariant to shift and scale: huge offsets and tiny scales give the same r.
  std::vector<double> x{1, 2, 3, 4, 5}, y{2, 1, 4, 3, 5}, xs, ys;
  for (double v : x) xs.push_back(1e-200 * v);
  for (double v : y) ys.push_back(1e200 * v);
  auto p = pearson(xs, ys);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->r, 0.8, 1e-15);
}

}  // namespace
}  // namespace dc::study
