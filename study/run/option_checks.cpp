#include "study/run/option_checks.h"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "volume/base/format.h"

namespace dc::study::cli {
namespace {

std::string show(double v) {
  return strf("%g", v);
}

}  // namespace

CLI::Validator realIn(double lo, double hi, Ends ends) {
  const bool openLo = ends == Ends::kOpenLow || ends == Ends::kOpen;
  const bool openHi = ends == Ends::kOpenHigh || ends == Ends::kOpen;
  const std::string range =
      std::string(openLo ? "(" : "[") + show(lo) + ", " + show(hi) + (openHi ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || p != end || ec == std::errc::invalid_argument)
          return "\"" + text + "\" is not a number";
        const bool inside = std::isfinite(v) && ec != std::errc::result_out_of_range &&
                            (openLo ? v > lo : v >= lo) && (openHi ? v < hi : v <= hi);
        if (!inside) return text + " is outside " + range;
        return {};
      },
      "in " + range);
}

CLI::Validator integerIn(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || p != end || ec == std::errc::invalid_argument)
          return "\"" + text + "\" is not an integer";
        if (ec == std::errc::result_out_of_range || v < lo || v > hi)
          return text + " is outside " + range;
        return {};
      },
      "integer in " + range);
}

CLI::Validator unsignedInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || p != end || ec == std::errc::invalid_argument)
          return "\"" + text + "\" is not an integer in [0, 2^64 - 1]";
        if (ec == std::errc::result_out_of_range) return text + " is outside [0, 2^64 - 1]";
        return {};
      },
      "integer in [0, 2^64 - 1]");
}

Result<void> checkGantryAngle(double thetaDeg, double minDeg, double maxDeg,
                              const std::string& option) {
  if (!(std::isfinite(thetaDeg) && thetaDeg >= minDeg && thetaDeg <= maxDeg))
    return badUsage(strf("%s: %g° is outside the geometry's gantry range [%g, %g]°", option.c_str(),
                         thetaDeg, minDeg, maxDeg));
  return {};
}

}  // namespace dc::study::cli
