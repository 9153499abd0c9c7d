#include "volume/base/check.h"

#include <gtest/gtest.h>

#include <string>

namespace dc {
namespace {

// A passing check does nothing and evaluates each operand exactly once.
TEST(Check, PassingChecksEvaluateOperandsOnce) {
  int calls = 0;
  const auto next = [&] { return ++calls; };
  DC_CHECK(next() == 1);
  DC_CHECK_EQ(next(), 2);
  DC_CHECK_NE(next(), 0);
  DC_CHECK_LT(next(), 5);
  DC_CHECK_LE(next(), 5);
  DC_CHECK_GT(next(), 5);
  DC_CHECK_GE(next(), 7);
  EXPECT_EQ(calls, 7);
}

// A failing check names the file and line and the expression, and aborts.
TEST(CheckDeathTest, FailureNamesFileLineAndExpression) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the pool's threads may be running
  const int n = 0;
  EXPECT_DEATH(DC_CHECK(n > 0), "check_test\\.cpp:[0-9]+: check failed: n > 0");
}

// A failing comparison prints both operands' values.
TEST(CheckDeathTest, ComparisonPrintsBothOperands) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the pool's threads may be running
  const int width = 3, limit = 8;
  EXPECT_DEATH(DC_CHECK_GE(width, limit),
               "check_test\\.cpp:[0-9]+: check failed: width >= limit \\(3 vs 8\\)");
  const std::string name = "ct";
  EXPECT_DEATH(DC_CHECK_EQ(name, std::string("pet")),
               "name == std::string\\(\"pet\"\\) \\(ct vs pet\\)");
  const unsigned char byte = 65;
  EXPECT_DEATH(DC_CHECK_LT(byte, 10), "\\(65 vs 10\\)");
  EXPECT_DEATH(DC_CHECK_EQ(0.5, 0.25), "\\(0.5 vs 0.25\\)");
}

}  // namespace
}  // namespace dc
