#include "volume/empty_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "volume/base/parallel_for.h"

namespace dc::volume {
namespace {

template <class T>
void cellRange(std::span<const T> vox, const Dims& d, int a, int b, int c, float& lo, float& hi) {
  const auto range = [](int cell, std::int64_t n, std::int64_t& from, std::int64_t& to) {
    from = std::min<std::int64_t>(std::int64_t{cell} * MinMaxGrid::kCell, n - 1);
    to = std::min<std::int64_t>(std::int64_t{cell + 1} * MinMaxGrid::kCell, n - 1);
  };
  std::int64_t i0, i1, j0, j1, k0, k1;
  range(a, d[0], i0, i1);
  range(b, d[1], j0, j1);
  range(c, d[2], k0, k1);
  T mn = std::numeric_limits<T>::max(), mx = std::numeric_limits<T>::lowest();
  for (std::int64_t k = k0; k <= k1; ++k) {
    for (std::int64_t j = j0; j <= j1; ++j) {
      const T* row = vox.data() + d[0] * (j + d[1] * k);
      for (std::int64_t i = i0; i <= i1; ++i) {
        if constexpr (std::is_floating_point_v<T>) {
          if (!std::isfinite(row[i])) continue;  // outside the data: no sample sees it
        }
        mn = std::min(mn, row[i]);
        mx = std::max(mx, row[i]);
      }
    }
  }
  lo = static_cast<float>(mn);
  hi = static_cast<float>(mx);
}

// One line of the separable chessboard transform: d[i] ← min over j of max(|i − j|, d[j]),
// searching outwards only while the offset can still beat the best found.
void minMaxLine(std::uint8_t* d, std::int64_t n, std::int64_t stride, std::vector<int>& tmp) {
  tmp.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    int best = d[i * stride];
    for (std::int64_t r = 1; r < best; ++r) {
      if (i - r >= 0)
        best = std::min(best, std::max(static_cast<int>(r), int{d[(i - r) * stride]}));
      if (i + r < n) best = std::min(best, std::max(static_cast<int>(r), int{d[(i + r) * stride]}));
      if (i - r < 0 && i + r >= n) break;
    }
    tmp[static_cast<std::size_t>(i)] = best;
  }
  for (std::int64_t i = 0; i < n; ++i)
    d[i * stride] = static_cast<std::uint8_t>(tmp[static_cast<std::size_t>(i)]);
}

}  // namespace

MinMaxGrid::MinMaxGrid(const Volume& volume, int threads) {
  const Dims& d = volume.dims();
  const auto count = [](std::int64_t n) {
    return static_cast<int>(std::max<std::int64_t>(1, (n - 1 + kCell - 1) / kCell));
  };
  cells_ = glm::ivec3(count(d[0]), count(d[1]), count(d[2]));
  const std::size_t n = static_cast<std::size_t>(cells_.x) * cells_.y * cells_.z;
  min_.resize(n);
  max_.resize(n);
  // One slab of cells (along z) per chunk.
  parallelFor(cells_.z, threads, [&](std::int64_t slab) {
    const int c = static_cast<int>(slab);
    for (int b = 0; b < cells_.y; ++b) {
      for (int a = 0; a < cells_.x; ++a) {
        const int i = cellIndex(a, b, c);
        visitVoxels(volume, [&](auto vox) { cellRange(vox, d, a, b, c, min_[i], max_[i]); });
      }
    }
  });
}

std::vector<std::uint8_t> MinMaxGrid::visibleCells(const TfTable& table) const {
  std::vector<std::uint8_t> v(min_.size());
  // A cell without a finite voxel keeps min > max: nothing in it can be seen.
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = min_[i] <= max_[i] && table.anyVisible(min_[i], max_[i]) ? 1 : 0;
  return v;
}

std::vector<std::uint8_t> MinMaxGrid::emptyDistance(
    const std::vector<std::uint8_t>& visible) const {
  std::vector<std::uint8_t> d(visible.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = visible[i] ? 0 : kMaxDistance;
  // L∞ distance is separable: min over q of max(|Δx|, |Δy|, |Δz|) taken one axis at a time.
  const std::int64_t nx = cells_.x, ny = cells_.y, nz = cells_.z;
  std::vector<int> tmp;
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t y = 0; y < ny; ++y) minMaxLine(d.data() + nx * (y + ny * z), nx, 1, tmp);
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t x = 0; x < nx; ++x) minMaxLine(d.data() + x + nx * ny * z, ny, nx, tmp);
  for (std::int64_t y = 0; y < ny; ++y)
    for (std::int64_t x = 0; x < nx; ++x) minMaxLine(d.data() + x + nx * y, nz, nx * ny, tmp);
  return d;
}

}  // namespace dc::volume
