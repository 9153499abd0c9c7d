#include "study/data/latin_square.h"

#include <algorithm>

#include "volume/base/check.h"

namespace dc::study {

std::vector<std::vector<int>> balancedLatinSquare(int n) {
  DC_CHECK_GE(n, 1);
  // First row 0, 1, n−1, 2, n−2, ...; each further row adds 1 (mod n).
  std::vector<int> first;
  first.reserve(n);
  for (int i = 0, lo = 1, hi = n - 1; i < n; ++i) {
    if (i == 0)
      first.push_back(0);
    else if (i % 2 == 1)
      first.push_back(lo++);
    else
      first.push_back(hi--);
  }
  std::vector<std::vector<int>> rows;
  for (int r = 0; r < n; ++r) {
    std::vector<int> row(n);
    for (int i = 0; i < n; ++i) row[i] = (first[i] + r) % n;
    rows.push_back(std::move(row));
  }
  if (n % 2 == 1 && n > 1) {
    for (int r = 0; r < n; ++r) {
      std::vector<int> mirror(rows[r].rbegin(), rows[r].rend());
      rows.push_back(std::move(mirror));
    }
  }
  return rows;
}

std::vector<int> conditionOrder(int conditions, int participantNumber) {
  const auto rows = balancedLatinSquare(conditions);
  const int count = static_cast<int>(rows.size());
  const int r = ((participantNumber - 1) % count + count) % count;
  return rows[r];
}

}  // namespace dc::study
