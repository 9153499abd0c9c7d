// Checks of programmer contracts, on in every build: on failure they print file:line, the
// expression and (for the comparisons) both operands to stderr, then abort. What a user or
// the environment can cause is reported through Result/Error instead (volume/base/result.h).
#pragma once

#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>

namespace dc::detail {

[[noreturn]] void checkFailed(const char* file, int line, const char* expression,
                              const std::string& operands);

template <class T>
std::string checkOperand(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_integral_v<T> && sizeof(T) == 1) {
    return std::to_string(static_cast<int>(v));  // a number, not a character
  } else if constexpr (requires(std::ostream & os) { os << v; }) {
    std::ostringstream os;
    os << v;
    return os.str();
  } else {
    return "(not printable)";
  }
}

template <class A, class B>
[[noreturn]] void checkOpFailed(const char* file, int line, const char* expression, const A& a,
                                const B& b) {
  checkFailed(file, line, expression, checkOperand(a) + " vs " + checkOperand(b));
}

}  // namespace dc::detail

#define DC_CHECK(cond)                                                     \
  do {                                                                     \
    if (!(cond)) ::dc::detail::checkFailed(__FILE__, __LINE__, #cond, ""); \
  } while (false)

// Each operand is evaluated once.
#define DC_CHECK_OP_(op, a, b)                                                                  \
  do {                                                                                          \
    const auto& dcCheckA_ = (a);                                                                \
    const auto& dcCheckB_ = (b);                                                                \
    if (!(dcCheckA_ op dcCheckB_))                                                              \
      ::dc::detail::checkOpFailed(__FILE__, __LINE__, #a " " #op " " #b, dcCheckA_, dcCheckB_); \
  } while (false)

#define DC_CHECK_EQ(a, b) DC_CHECK_OP_(==, a, b)
#define DC_CHECK_NE(a, b) DC_CHECK_OP_(!=, a, b)
#define DC_CHECK_LT(a, b) DC_CHECK_OP_(<, a, b)
#define DC_CHECK_LE(a, b) DC_CHECK_OP_(<=, a, b)
#define DC_CHECK_GT(a, b) DC_CHECK_OP_(>, a, b)
#define DC_CHECK_GE(a, b) DC_CHECK_OP_(>=, a, b)
