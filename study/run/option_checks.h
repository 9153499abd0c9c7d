// Checks for numeric command-line options (CLI11 validators): every value must parse as a
// finite number inside a stated range, which --help shows beside the option. A refusal is a
// usage error: exit 2 with one line naming the option and the range.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "volume/base/result.h"

namespace dc::study::cli {

enum class Ends { kClosed, kOpenLow, kOpenHigh, kOpen };  // [lo, hi], (lo, hi], [lo, hi), (lo, hi)

// A finite real in the range; applies to each element of a list option.
[[nodiscard]] CLI::Validator realIn(double lo, double hi, Ends ends = Ends::kClosed);
// An integer (no fraction, no exponent) in [lo, hi].
[[nodiscard]] CLI::Validator integerIn(long long lo, long long hi);
// An unsigned integer: digits only (no sign), at most 2^64 − 1.
[[nodiscard]] CLI::Validator unsignedInteger();

// The gantry range a command's angles must lie in: usage error naming `option` otherwise.
[[nodiscard]] Result<void> checkGantryAngle(double thetaDeg, double minDeg, double maxDeg,
                                            const std::string& option);

}  // namespace dc::study::cli
