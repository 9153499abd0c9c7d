// Balanced Latin squares for counterbalancing condition order (first-order carry-over:
// every condition follows every other equally often).
#pragma once

#include <vector>

namespace dc::study {

// Williams' design: n rows for even n; for odd n the n rows and their mirror images (2n rows),
// so for 3 conditions all 6 orders. Entries are condition indices 0..n-1. n must be ≥ 1.
[[nodiscard]] std::vector<std::vector<int>> balancedLatinSquare(int n);

// The order for a participant numbered from 1 (rows used in turn, then again).
[[nodiscard]] std::vector<int> conditionOrder(int conditions, int participantNumber);

}  // namespace dc::study
