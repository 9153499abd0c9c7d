// Balanced Latin squares: every order used, each condition once per position and row,
// and every ordered pair of neighbours equally often.
#include "study/data/latin_square.h"

#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>

namespace dc::study {
namespace {

TEST(LatinSquare, ThreeCuesGiveAllSixOrders) {
  // For 3 conditions the square has 6 rows, all distinct permutations.
  const auto rows = balancedLatinSquare(3);
  ASSERT_EQ(rows.size(), 6u);
  std::set<std::vector<int>> distinct(rows.begin(), rows.end());
  EXPECT_EQ(distinct.size(), 6u);
  for (const auto& r : rows) {
    auto s = r;
    std::sort(s.begin(), s.end());
    EXPECT_EQ(s, (std::vector<int>{0, 1, 2}));
  }
}

TEST(LatinSquare, BalancedForFirstOrderCarryOver) {
  // Positions are balanced and each ordered neighbour pair occurs equally often (n = 1..9).
  for (int n = 1; n <= 9; ++n) {
    const auto rows = balancedLatinSquare(n);
    const std::size_t expectRows = (n % 2 == 1 && n > 1) ? 2 * n : n;
    ASSERT_EQ(rows.size(), expectRows) << n;
    for (int pos = 0; pos < n; ++pos) {
      std::map<int, int> count;
      for (const auto& r : rows) ++count[r[pos]];
      for (int c = 0; c < n; ++c) EXPECT_EQ(count[c], static_cast<int>(rows.size()) / n) << n;
    }
    std::map<std::pair<int, int>, int> pairs;
    for (const auto& r : rows) {
      for (int i = 0; i + 1 < n; ++i) ++pairs[{r[i], r[i + 1]}];
    }
    if (n > 1) {
      EXPECT_EQ(pairs.size(), static_cast<std::size_t>(n * (n - 1))) << n;
      const int want = pairs.begin()->second;
      for (const auto& [p, k] : pairs) EXPECT_EQ(k, want) << n;
    }
  }
}

TEST(LatinSquare, ParticipantNumbersCycleThroughRows) {
  // Participants 1..6 get the six orders; participant 7 starts the cycle again.
  std::set<std::vector<int>> seen;
  for (int p = 1; p <= 6; ++p) seen.insert(conditionOrder(3, p));
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(conditionOrder(3, 7), conditionOrder(3, 1));
  EXPECT_EQ(conditionOrder(3, 1), (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace dc::study
