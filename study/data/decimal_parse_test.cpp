// Exact decimal parsing and offset shifting.
#include "study/data/decimal_parse.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dc::study {
namespace {

TEST(DecimalParse, MantissaAndExponent) {
  // Plain, signed, fractional and exponent forms give the exact mantissa and power of ten.
  auto a = parseDecimal("1000000000000.4");
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->mantissa == static_cast<Int128>(10000000000004LL));
  EXPECT_EQ(a->exponent, -1);
  auto b = parseDecimal("  -12.500e3 ");
  ASSERT_TRUE(b);
  EXPECT_TRUE(b->mantissa == -125);
  EXPECT_EQ(b->exponent, 2);
  EXPECT_EQ(b->approx, -12500.0);
  auto c = parseDecimal("+.25");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->approx, 0.25);
  auto z = parseDecimal("0.000");
  ASSERT_TRUE(z);
  EXPECT_TRUE(z->mantissa == 0);
  EXPECT_EQ(z->approx, 0.0);
}

TEST(DecimalParse, RejectsJunk) {
  // Anything that is not a whole number token is refused rather than half-read.
  for (const char* bad : {"", " ", "1.2.3", "12abc", "e5", "1e", "--1", "0x10", "1,5", "."})
    EXPECT_FALSE(parseDecimal(bad)) << bad;
  EXPECT_TRUE(parseDecimal("123456789012345678901234567890123456"));            // 36 digits
  EXPECT_TRUE(parseDecimal("1000000000000000000000000000000000000000000000"));  // zeros
}

TEST(DecimalParse, MoreThan36DigitsAreRoundedNotRefused) {
  // 37 and more significant digits parse: the mantissa keeps 36 (rounded half up, carries
  // included) and the double is the correctly rounded value of the whole text.
  auto d = parseDecimal("1234567890123456789012345678901234567");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->approx, 1234567890123456789012345678901234567.0);
  EXPECT_EQ(decimalText(d->mantissa, d->exponent), "1234567890123456789012345678901234570");
  auto up = parseDecimal("-1000000000000000000000000000000000005");
  ASSERT_TRUE(up);
  EXPECT_EQ(decimalText(up->mantissa, up->exponent), "-1000000000000000000000000000000000010");
  auto carry = parseDecimal("9.9999999999999999999999999999999999999");  // 38 nines
  ASSERT_TRUE(carry);
  EXPECT_EQ(decimalText(carry->mantissa, carry->exponent), "10." + std::string(35, '0'));
  EXPECT_EQ(carry->approx, 10.0);
  auto zeros = parseDecimal("1000000000000000000000000000000000000.0000000000000000000000000001");
  ASSERT_TRUE(zeros);
  EXPECT_EQ(decimalText(zeros->mantissa, zeros->exponent), "1" + std::string(36, '0'));
  EXPECT_EQ(zeros->approx, 1e36);
  auto small = parseDecimal("0.12345678901234567890123456789012345678e-5");
  ASSERT_TRUE(small);
  EXPECT_EQ(small->approx, 0.12345678901234567890123456789012345678e-5);
  auto big = parseDecimal("12345678901234567890123456789012345678e400");
  ASSERT_TRUE(big);
  EXPECT_TRUE(std::isinf(big->approx));
}

TEST(DecimalParse, ShiftNearTheDoubleMaximumStaysFinite) {
  // 1e308 - (-1.5e308) overflows: such a column goes unshifted instead of turning into inf.
  std::vector<Decimal> d;
  for (const char* t : {"1e308", "-1.5e308", "0.9e308", "-1.4e308"}) d.push_back(*parseDecimal(t));
  const ShiftedValues s = shiftDecimals(d);
  EXPECT_EQ(s.offset, 0.0);
  EXPECT_EQ(s.offsetText, "0");
  ASSERT_EQ(s.values.size(), 4u);
  EXPECT_EQ(s.values[0], 1e308);
  EXPECT_EQ(s.values[1], -1.5e308);
}

TEST(DecimalParse, SpecialValues) {
  // nan and inf are recognised (so callers can reject them with a line number).
  EXPECT_EQ(parseDecimal("NaN")->kind, Decimal::Kind::kNaN);
  EXPECT_EQ(parseDecimal("-inf")->kind, Decimal::Kind::kNegInf);
  EXPECT_EQ(parseDecimal("Infinity")->kind, Decimal::Kind::kPosInf);
  auto huge = parseDecimal("1e400");
  ASSERT_TRUE(huge);
  EXPECT_TRUE(std::isinf(huge->approx));
  auto tiny = parseDecimal("1e-400");
  ASSERT_TRUE(tiny);
  EXPECT_EQ(tiny->approx, 0.0);
}

TEST(DecimalParse, ShiftIsExact) {
  // Subtracting the offset happens before rounding: stiff values keep their small differences.
  std::vector<Decimal> d;
  for (const char* t : {"1000000000000.4", "1000000000000.3", "1000000000000.5"})
    d.push_back(*parseDecimal(t));
  auto s = shiftDecimals(d);
  EXPECT_EQ(s.offsetText, "1000000000000.4");  // the median
  EXPECT_EQ(s.values[0], 0.0);
  EXPECT_EQ(s.values[1], -0.1);
  EXPECT_EQ(s.values[2], 0.1);
  // Naive conversion loses these digits: the difference of the doubles is not 0.1.
  EXPECT_NE(d[2].approx - d[0].approx, 0.1);
}

TEST(DecimalParse, ShiftMixedExponentsAndSpecials) {
  // Different decimal exponents align exactly; non-finite values pass through.
  std::vector<Decimal> d;
  for (const char* t : {"2.5e-3", "100", "nan", "7"}) d.push_back(*parseDecimal(t));
  auto s = shiftDecimals(d);
  EXPECT_EQ(s.offsetText, "7");
  EXPECT_EQ(s.values[0], -6.9975);  // exact difference, rounded once
  EXPECT_EQ(s.values[1], 93.0);
  EXPECT_TRUE(std::isnan(s.values[2]));
  EXPECT_EQ(s.values[3], 0.0);
  // Exponents too far apart for 128-bit integers fall back to double arithmetic.
  std::vector<Decimal> far{*parseDecimal("1e300"), *parseDecimal("1e-300"),
                           *parseDecimal("1e-300")};
  auto f = shiftDecimals(far);
  EXPECT_EQ(f.values[0], 1e300 - 1e-300);
}

TEST(DecimalParse, ConversionIsCorrectlyRounded) {
  // Both the fast path (|m| <= 2^53, |e| <= 22) and the text path round to nearest, as strtod.
  for (const char* t :
       {"0.1", "1000000000000.4", "123.456e-7", "9007199254740993", "1e23", "8.98846567431158e307",
        "4.9e-324", "0.30000000000000004441", "123456789012345678901234567890e-10"}) {
    auto d = parseDecimal(t);
    ASSERT_TRUE(d) << t;
    EXPECT_EQ(d->approx, std::strtod(t, nullptr)) << t;
  }
}

TEST(DecimalParse, DecimalText) {
  // The offset is printable exactly.
  EXPECT_EQ(decimalText(-125, -3), "-0.125");
  EXPECT_EQ(decimalText(42, 2), "4200");
  EXPECT_EQ(decimalText(5, -1), "0.5");
  EXPECT_EQ(decimalText(1, 400), "1e400");
}

}  // namespace
}  // namespace dc::study
