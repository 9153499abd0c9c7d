#include "volume/histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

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

namespace {

// The sorted values' element k (0-based) from per-stored-value counts, scaled; counts are in
// stored order, so a negative slope reverses the order.
struct CountedValues {
  std::vector<std::uint64_t> counts;  // per stored value, offset by `base`
  std::int64_t base = 0;
  std::uint64_t total = 0;
  ValueScaling scaling;

  [[nodiscard]] double element(std::uint64_t k) const {
    const bool reversed = scaling.slope < 0;
    if (reversed) k = total - 1 - k;
    std::uint64_t cum = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      cum += counts[i];
      if (cum > k) return scaling.apply(static_cast<double>(base + static_cast<std::int64_t>(i)));
    }
    return scaling.apply(static_cast<double>(base + static_cast<std::int64_t>(counts.size()) - 1));
  }
};

template <class T>
CountedValues countValues(std::span<const T> voxels, const ValueScaling& s) {
  CountedValues c;
  c.scaling = s;
  c.base = std::numeric_limits<T>::min();
  c.counts.assign(std::size_t{1} << (8 * sizeof(T)), 0);
  for (const T x : voxels)
    c.counts[static_cast<std::size_t>(static_cast<std::int64_t>(x) - c.base)]++;
  c.total = voxels.size();
  return c;
}

// numpy's "linear" interpolation between the order statistics at floor(h) and floor(h) + 1.
template <class At>
std::vector<double> interpolate(std::span<const double> qs, std::uint64_t n, At&& at) {
  std::vector<double> out;
  for (double q : qs) {
    if (n == 0) {
      out.push_back(std::nan(""));
      continue;
    }
    const double h = std::clamp(q, 0.0, 1.0) * static_cast<double>(n - 1);
    const auto k = static_cast<std::uint64_t>(std::floor(h));
    const double f = h - static_cast<double>(k);
    const double a = at(k);
    out.push_back(f > 0 && k + 1 < n ? a + f * (at(k + 1) - a) : a);
  }
  return out;
}

}  // namespace

std::vector<double> voxelPercentiles(const Volume& volume, std::span<const double> qs) {
  const ValueScaling s = volume.scaling();
  if (volume.type() != ScalarType::kF32 && std::isfinite(s.slope) && std::isfinite(s.intercept) &&
      s.slope != 0) {
    const CountedValues c = visitVoxels(volume, [&](auto voxels) {
      using T = typename decltype(voxels)::value_type;
      if constexpr (std::is_same_v<std::remove_const_t<T>, float>) {
        return CountedValues{};
      } else {
        return countValues<std::remove_const_t<T>>(voxels, s);
      }
    });
    return interpolate(qs, c.total, [&](std::uint64_t k) { return c.element(k); });
  }
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(volume.voxelCount()));
  visitVoxels(volume, [&](auto voxels) {
    for (auto x : voxels) {
      const double v = s.apply(static_cast<double>(x));
      if (std::isfinite(v)) values.push_back(v);
    }
  });
  return interpolate(qs, values.size(), [&](std::uint64_t k) {
    auto it = values.begin() + static_cast<std::ptrdiff_t>(k);
    std::nth_element(values.begin(), it, values.end());
    return *it;
  });
}

}  // namespace dc::volume
