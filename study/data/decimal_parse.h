// Decimal text to double through an exact decimal offset, so stiff data keep their digits.
//
// Numbers such as 1000000000000.4 carry 13 constant leading digits; converting them to double
// first and centring later leaves ~3 digits for the variation. Instead each value is parsed as
// an integer mantissa and a power of ten, a common decimal offset is subtracted exactly in
// integer arithmetic, and only the small difference is rounded (once) to double.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dc::study {

// 128-bit integers (a GCC/Clang extension; -Wpedantic is told so once here).
__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

// value = mantissa * 10^exponent; kind marks the special values.
struct Decimal {
  enum class Kind { kFinite, kNaN, kPosInf, kNegInf };
  Kind kind = Kind::kFinite;
  Int128 mantissa = 0;
  int exponent = 0;
  double approx = 0.0;  // nearest double to the value (strtod), for ordering and fallback
};

// Parses "[+-]digits[.digits][(e|E)[+-]digits]", "nan", "inf", "infinity" (case-insensitive),
// with surrounding blanks allowed. Returns nullopt for anything else (including empty text).
// Beyond 36 significant digits the mantissa keeps the first 36, rounded (relative 1e-36);
// approx is still the correctly rounded double of the whole text.
[[nodiscard]] std::optional<Decimal> parseDecimal(std::string_view text);

// Values shifted by a common exact decimal offset: value[i] = x[i] - offset, each rounded once.
// Location statistics add `offset` back; spread, F and r are shift-invariant.
struct ShiftedValues {
  std::string offsetText;  // the offset as exact decimal text (e.g. "1000000000000.4")
  double offset = 0.0;     // nearest double to the offset
  std::vector<double> values;
};

// Chooses the offset as the median finite value (so differences stay small), subtracts it
// exactly and converts. Non-finite values pass through as NaN/±inf. When a difference cannot
// be formed exactly (exponents more than ~36 decades apart) it falls back to
// approx - offset, which only happens for data that is not stiff. When a difference would
// overflow (values near ±1.8e308 of both signs) the offset is 0 and the values are unshifted.
[[nodiscard]] ShiftedValues shiftDecimals(std::span<const Decimal> decimals);

// Exact decimal text of m * 10^e (no exponent notation for modest e).
[[nodiscard]] std::string decimalText(Int128 mantissa, int exponent);

}  // namespace dc::study
