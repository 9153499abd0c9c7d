#include "volume/histogram.h"

#include <algorithm>
#include <cmath>

namespace dc::volume {

double Histogram::quantile(double q) const {
  if (total == 0 || counts.empty()) return lo;
  q = std::clamp(q, 0.0, 1.0);
  const double target = q * static_cast<double>(total);
  double cum = 0.0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    const double next = cum + static_cast<double>(counts[b]);
    if (next >= target && counts[b] > 0) {
      const double f = (target - cum) / static_cast<double>(counts[b]);
      return lo + (static_cast<double>(b) + f) * binWidth();
    }
    cum = next;
  }
  return hi;
}

double Histogram::mean() const {
  if (total == 0) return std::nan("");
  double s = 0.0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    s += static_cast<double>(counts[b]) * (lo + (b + 0.5) * binWidth());
  }
  return s / static_cast<double>(total);
}

Histogram computeHistogram(const Volume& volume, int bins) {
  auto [lo, hi] = volume.valueRange();
  return computeHistogram(volume, bins, lo, hi);
}

Histogram computeHistogram(const Volume& volume, int bins, double lo, double hi) {
  Histogram h;
  bins = std::max(bins, 1);
  h.counts.assign(bins, 0);
  h.lo = lo;
  h.hi = hi > lo ? hi : lo + 1.0;  // a constant volume gets one unit-wide range
  const auto s = volume.scaling();
  const double scale = bins / (h.hi - h.lo);
  visitVoxels(volume, [&](auto voxels) {
    for (auto x : voxels) {
      const double v = s.apply(static_cast<double>(x));
      if (!std::isfinite(v)) continue;
      const double f = (v - h.lo) * scale;
      if (f < 0.0 || f > bins) continue;
      h.counts[std::min(static_cast<int>(f), bins - 1)]++;
      h.total++;
    }
  });
  return h;
}

}  // namespace dc::volume
