#include "study/data/decimal_parse.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace dc::study {
namespace {

constexpr int kMaxDigits = 36;        // significant digits an Int128 mantissa holds with room
constexpr int kMaxExponent = 100000;  // beyond this a double is 0 or inf anyway

bool equalsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i]) return false;
  }
  return true;
}

std::string_view trim(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

// Decimal digits of v into buf (at least 40 chars); returns the count.
int writeDigits(UInt128 v, char* buf) {
  char tmp[40];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + static_cast<int>(v % 10));
    v /= 10;
  } while (v > 0);
  for (int i = 0; i < n; ++i) buf[i] = tmp[n - 1 - i];
  return n;
}

std::string digitsOf(UInt128 v) {
  char buf[40];
  return std::string(buf, static_cast<std::size_t>(writeDigits(v, buf)));
}

UInt128 magnitude(Int128 m) {
  return m < 0 ? static_cast<UInt128>(-(m + 1)) + 1 : static_cast<UInt128>(m);
}

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// Correctly rounded m * 10^e. Fast path (Clinger 1990): when |m| <= 2^53 and |e| <= 22 both
// m and 10^|e| are exact doubles, so one multiplication or division rounds once, correctly.
// Otherwise one decimal-to-binary conversion of the exact text.
double toDouble(Int128 m, int e) {
  if (magnitude(m) <= (UInt128{1} << 53) && e >= -22 && e <= 22) {
    const double v = static_cast<double>(m);
    return e >= 0 ? v * kPow10[e] : v / kPow10[-e];
  }
  char buf[64];
  int len = 0;
  if (m < 0) buf[len++] = '-';
  len += writeDigits(magnitude(m), buf + len);
  buf[len++] = 'e';
  len += std::snprintf(buf + len, sizeof buf - static_cast<std::size_t>(len), "%d", e);
  double v = 0.0;
  auto res = std::from_chars(buf, buf + len, v);
  if (res.ec == std::errc::result_out_of_range) {
    // from_chars leaves v unchanged on range errors: decide between 0 and inf by the exponent.
    const double mag = e > 0 ? std::numeric_limits<double>::infinity() : 0.0;
    return m < 0 ? -mag : mag;
  }
  return v;
}

// The correctly rounded double of already validated decimal text (for more digits than a
// mantissa holds).
double fullTextToDouble(std::string_view text, bool negative, bool huge) {
  std::string_view s = trim(text);
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  double v = 0.0;
  auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range)
    v = huge ? std::numeric_limits<double>::infinity() : 0.0;
  return negative ? -v : v;
}

// m * 10^s without overflow, or false.
bool scaleUp(Int128 m, int s, Int128& out) {
  out = m;
  for (int i = 0; i < s; ++i)
    if (__builtin_mul_overflow(out, static_cast<Int128>(10), &out)) return false;
  return true;
}

}  // namespace

std::optional<Decimal> parseDecimal(std::string_view text) {
  std::string_view s = trim(text);
  Decimal d;
  bool negative = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  if (equalsNoCase(s, "nan")) {
    d.kind = Decimal::Kind::kNaN;
    d.approx = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  if (equalsNoCase(s, "inf") || equalsNoCase(s, "infinity")) {
    d.kind = negative ? Decimal::Kind::kNegInf : Decimal::Kind::kPosInf;
    d.approx = negative ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity();
    return d;
  }
  // Significant digits accumulate into m; zeros after them wait in `pending` so that
  // trailing zeros become exponent instead of mantissa digits. Digits beyond kMaxDigits are
  // dropped into the exponent with the mantissa rounded half up (a relative 1e-36, far below
  // a double's resolution); `approx` is then converted from the full text.
  Int128 m = 0;
  int digits = 0, pending = 0, exponent = 0;
  bool any = false, dropping = false, roundUp = false;
  auto digit = [&](char c) {
    any = true;
    if (dropping) {
      ++exponent;
      return;
    }
    if (c == '0') {
      if (digits > 0) ++pending;
      return;
    }
    for (; pending > 0 && digits < kMaxDigits; --pending, ++digits) m *= 10;
    if (digits == kMaxDigits) {
      // This digit and any zeros still pending are the first dropped ones.
      dropping = true;
      roundUp = pending == 0 && c >= '5';
      exponent += pending + 1;
      pending = 0;
      return;
    }
    m = m * 10 + (c - '0');
    ++digits;
  };
  std::size_t i = 0;
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) digit(s[i]);
  if (i < s.size() && s[i] == '.') {
    for (++i; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
      digit(s[i]);
      --exponent;
    }
  }
  if (!any) return std::nullopt;
  if (roundUp) ++m;  // at most 10^36: still fits
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    int expSign = 1;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) expSign = s[i++] == '-' ? -1 : 1;
    if (i >= s.size()) return std::nullopt;
    long e = 0;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i)
      e = std::min<long>(e * 10 + (s[i] - '0'), 10L * kMaxExponent);
    exponent += static_cast<int>(expSign * e);
  }
  if (i != s.size()) return std::nullopt;
  exponent = m == 0 ? 0 : exponent + pending;
  if (std::abs(exponent) > kMaxExponent) exponent = exponent > 0 ? kMaxExponent : -kMaxExponent;
  d.mantissa = negative ? -m : m;
  d.exponent = exponent;
  d.approx =
      dropping ? fullTextToDouble(text, negative, exponent > 0) : toDouble(d.mantissa, d.exponent);
  if (negative && m == 0) d.approx = -0.0;
  return d;
}

std::string decimalText(Int128 mantissa, int exponent) {
  if (mantissa == 0) return "0";
  std::string out;
  if (mantissa < 0) out.push_back('-');
  std::string d = digitsOf(magnitude(mantissa));
  if (exponent >= 0 && exponent <= 20) {
    out.append(d).append(static_cast<std::size_t>(exponent), '0');
  } else if (exponent < 0 && -exponent <= 40) {
    const auto point = static_cast<std::size_t>(-exponent);
    if (d.size() <= point) out.append(point - d.size() + 1, '0');
    out.append(d);
    out.insert(out.size() - point, 1, '.');
  } else {
    out.append(d).append("e").append(std::to_string(exponent));
  }
  return out;
}

ShiftedValues shiftDecimals(std::span<const Decimal> decimals) {
  ShiftedValues out;
  out.values.resize(decimals.size());
  std::vector<std::size_t> finite;
  finite.reserve(decimals.size());
  for (std::size_t i = 0; i < decimals.size(); ++i)
    if (decimals[i].kind == Decimal::Kind::kFinite) finite.push_back(i);
  Decimal offset;  // zero when nothing is finite
  if (!finite.empty()) {
    auto mid = finite.begin() + static_cast<std::ptrdiff_t>(finite.size() / 2);
    std::nth_element(finite.begin(), mid, finite.end(), [&](std::size_t a, std::size_t b) {
      return decimals[a].approx < decimals[b].approx;
    });
    offset = decimals[*mid];
  }
  out.offset = offset.approx;
  out.offsetText = decimalText(offset.mantissa, offset.exponent);
  for (std::size_t i = 0; i < decimals.size(); ++i) {
    const Decimal& d = decimals[i];
    if (d.kind != Decimal::Kind::kFinite) {
      out.values[i] = d.approx;
      continue;
    }
    const int common = std::min(d.exponent, offset.exponent);
    Int128 a = 0, b = 0, diff = 0;
    if (scaleUp(d.mantissa, d.exponent - common, a) &&
        scaleUp(offset.mantissa, offset.exponent - common, b) &&
        !__builtin_sub_overflow(a, b, &diff)) {
      out.values[i] = diff == 0 ? 0.0 : toDouble(diff, common);
    } else {
      out.values[i] = d.approx - offset.approx;
    }
  }
  // Near the double maximum a difference can overflow (1e308 - -1.5e308) although every value
  // is finite; such data are not stiff, so they go unshifted (the statistics scale them).
  for (std::size_t i : finite)
    if (!std::isfinite(out.values[i])) {
      out.offset = 0.0;
      out.offsetText.assign(1, '0');  // not = "0": GCC 12 warns a false -Wrestrict there
      for (std::size_t j = 0; j < decimals.size(); ++j) out.values[j] = decimals[j].approx;
      break;
    }
  return out;
}

}  // namespace dc::study
