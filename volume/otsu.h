// Otsu's threshold and box smoothing over histogram counts: shared by the data-unit detector
// (volume/data_units) and the radiograph window (xray/drr).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace dc::volume {

// The bin index t maximising the between-class variance of bins [0, t] and the rest (bin
// indices as the values); 0 when no split has two non-empty classes.
template <typename Count>
[[nodiscard]] std::size_t otsuThreshold(const std::vector<Count>& c) {
  double sum = 0, total = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    sum += static_cast<double>(i) * static_cast<double>(c[i]);
    total += static_cast<double>(c[i]);
  }
  double w0 = 0, s0 = 0, best = -1;
  std::size_t bestT = 0;
  for (std::size_t t = 0; t + 1 < c.size(); ++t) {
    w0 += static_cast<double>(c[t]);
    s0 += static_cast<double>(t) * static_cast<double>(c[t]);
    if (w0 <= 0 || w0 >= total) continue;
    const double m0 = s0 / w0, m1 = (sum - s0) / (total - w0);
    const double v = w0 * (total - w0) * (m0 - m1) * (m0 - m1);
    if (v > best) {
      best = v;
      bestT = t;
    }
  }
  return bestT;
}

// Each bin the mean of the bins within `half` of it (fewer at the ends).
template <typename Count>
[[nodiscard]] std::vector<double> boxSmoothed(const std::vector<Count>& c, std::size_t half) {
  const std::size_t n = c.size();
  std::vector<double> prefix(n + 1, 0.0), s(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + static_cast<double>(c[i]);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= half ? i - half : 0, z = std::min(n, i + half + 1);
    s[i] = (prefix[z] - prefix[a]) / static_cast<double>(z - a);
  }
  return s;
}

}  // namespace dc::volume
