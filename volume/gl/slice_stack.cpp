#include "volume/gl/slice_stack.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "volume/base/check.h"

namespace dc::volume::gl {

std::vector<Span> splitAxis(int n, int limit) {
  DC_CHECK_GE(n, 1);
  DC_CHECK_GE(limit, 2);
  if (n <= limit) return {{0, n - 1}};
  std::vector<Span> spans;
  for (int s = 0;;) {
    const int e = std::min(s + limit - 1, n - 1);
    spans.push_back({s, e});
    if (e == n - 1) break;
    s = e;
  }
  return spans;
}

std::array<int, 2> planeAxes(int axis) {
  if (axis == 0) return {1, 2};
  if (axis == 1) return {0, 2};
  return {0, 1};
}

std::vector<double> slicePositions(int n, int slicesPerVoxel, bool tiling) {
  const int k = std::max(slicesPerVoxel, 1);
  if (!tiling) {
    std::vector<double> p(static_cast<std::size_t>(n - 1) * k + 1);
    for (std::size_t j = 0; j < p.size(); ++j) p[j] = static_cast<double>(j) / k;
    return p;
  }
  std::vector<double> p(static_cast<std::size_t>(n) * k);
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = -0.5 + (static_cast<double>(j) + 0.5) / k;
  return p;
}

LayerPair layersAt(double p, int n) {
  const double q = std::clamp(p, 0.0, static_cast<double>(n - 1));
  const int l0 = std::min(static_cast<int>(std::floor(q)), n - 1);
  const int l1 = std::min(l0 + 1, n - 1);
  return {l0, l1, static_cast<float>(q - l0)};
}

int spanHolding(const std::vector<Span>& spans, int layer0, int layer1) {
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (spans[i].first <= layer0 && layer1 <= spans[i].last) return static_cast<int>(i);
  }
  DC_CHECK(!"layers straddle no span");
  return 0;
}

SlicePlanes slicePlanes(const glm::dmat4& worldFromVoxel, int axis) {
  // The planes {x : (voxelFromWorld·x)_axis = p}: their normal is that row of voxelFromWorld.
  const glm::dmat3 voxelFromWorld = glm::inverse(glm::dmat3(worldFromVoxel));
  const glm::dvec3 row(voxelFromWorld[0][axis], voxelFromWorld[1][axis], voxelFromWorld[2][axis]);
  const double len = glm::length(row);
  return {row / len, 1.0 / len};
}

int dominantAxis(const glm::dvec3& viewDirWorld, const glm::dmat4& worldFromVoxel) {
  int best = 2;
  double bestCos = -1.0;
  for (int a : {2, 1, 0}) {
    const double c = std::abs(glm::dot(viewDirWorld, slicePlanes(worldFromVoxel, a).normal));
    if (c > bestCos + 1e-12) {
      best = a;
      bestCos = c;
    }
  }
  return best;
}

std::vector<int> backToFront(const std::vector<double>& positions, bool orthographic,
                             double viewAlongAxis, double eyePosition) {
  std::vector<int> order(positions.size());
  std::iota(order.begin(), order.end(), 0);
  if (orthographic) {
    if (viewAlongAxis > 0) std::reverse(order.begin(), order.end());
    return order;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::abs(positions[a] - eyePosition) > std::abs(positions[b] - eyePosition);
  });
  return order;
}

namespace {

// Clamped access to the normalised values of a typed volume.
template <class T>
struct Fetch {
  const T* data;
  std::int64_t nx, ny, nz;
  double slope, bias;  // normalised = stored·slope + bias
  [[nodiscard]] float at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    i = std::clamp<std::int64_t>(i, 0, nx - 1);
    j = std::clamp<std::int64_t>(j, 0, ny - 1);
    k = std::clamp<std::int64_t>(k, 0, nz - 1);
    return static_cast<float>(data[i + nx * (j + ny * k)] * slope + bias);
  }
};

// Calls f(fetch, i, j, k, texelIndex) for each texel of b in texel order.
template <class F>
void forEachTexel(const Volume& vol, const BrickBox& b, double lo, double hi, F&& f) {
  const double span = hi > lo ? hi - lo : 1.0;
  // Not a structured binding: the lambda below captures them (clang-tidy's clang 14 refuses).
  const std::array<int, 2> axes = planeAxes(b.axis);
  const int ua = axes[0], va = axes[1];
  const ValueScaling s = vol.scaling();
  visitVoxels(vol, [&](auto voxels) {
    using T = typename decltype(voxels)::element_type;
    const Fetch<std::remove_const_t<T>> fetch{voxels.data(),  vol.dims()[0],
                                              vol.dims()[1],  vol.dims()[2],
                                              s.slope / span, (s.intercept - lo) / span};
    std::size_t t = 0;
    std::array<std::int64_t, 3> ijk{};
    for (int l = b.layers.first; l <= b.layers.last; ++l) {
      ijk[b.axis] = l;
      for (int v = b.v.first; v <= b.v.last; ++v) {
        ijk[va] = v;
        for (int u = b.u.first; u <= b.u.last; ++u, ++t) {
          ijk[ua] = u;
          f(fetch, ijk[0], ijk[1], ijk[2], t);
        }
      }
    }
  });
}

// NaN maps to 0 in both (lround of NaN is undefined).
std::uint16_t unorm16(float x) {
  return std::isfinite(x)
             ? static_cast<std::uint16_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 65535.0f))
             : 0;
}
std::int16_t snorm16(float x) {
  return std::isfinite(x)
             ? static_cast<std::int16_t>(std::lround(std::clamp(x, -1.0f, 1.0f) * 32767.0f))
             : 0;
}

}  // namespace

std::vector<std::uint16_t> scalarTexels(const Volume& vol, const BrickBox& b, double lo, double hi,
                                        bool validity) {
  const std::size_t channels = validity ? 2 : 1;
  std::vector<std::uint16_t> out(b.texels() * channels);
  forEachTexel(vol, b, lo, hi, [&](const auto& fetch, auto i, auto j, auto k, std::size_t t) {
    const float x = fetch.at(i, j, k);
    const bool finite = std::isfinite(x);
    out[channels * t] = finite ? unorm16(x) : 0;
    if (validity) out[channels * t + 1] = finite ? 65535 : 0;
  });
  return out;
}

std::vector<std::uint16_t> classifiedTexels(const Volume& vol, const BrickBox& b, double lo,
                                            double hi, const std::vector<glm::vec4>& table) {
  std::vector<std::uint16_t> out(b.texels() * 4);
  const float last = static_cast<float>(table.size() - 1);
  forEachTexel(vol, b, lo, hi, [&](const auto& fetch, auto i, auto j, auto k, std::size_t t) {
    const float value = fetch.at(i, j, k);
    if (!std::isfinite(value)) return;  // outside the data: stays transparent black
    const float x = std::clamp(value, 0.0f, 1.0f) * last;
    const auto i0 = static_cast<std::size_t>(x);
    const std::size_t i1 = std::min(i0 + 1, table.size() - 1);
    const glm::vec4 c = glm::mix(table[i0], table[i1], x - static_cast<float>(i0));
    out[4 * t + 0] = unorm16(c.r * c.a);
    out[4 * t + 1] = unorm16(c.g * c.a);
    out[4 * t + 2] = unorm16(c.b * c.a);
    out[4 * t + 3] = unorm16(c.a);
  });
  return out;
}

std::vector<std::int16_t> gradientTexels(const Volume& vol, const BrickBox& b, double lo,
                                         double hi) {
  std::vector<std::int16_t> out(b.texels() * 3);
  forEachTexel(vol, b, lo, hi, [&](const auto& f, auto i, auto j, auto k, std::size_t t) {
    out[3 * t + 0] = snorm16(0.5f * (f.at(i + 1, j, k) - f.at(i - 1, j, k)));
    out[3 * t + 1] = snorm16(0.5f * (f.at(i, j + 1, k) - f.at(i, j - 1, k)));
    out[3 * t + 2] = snorm16(0.5f * (f.at(i, j, k + 1) - f.at(i, j, k - 1)));
  });
  return out;
}

}  // namespace dc::volume::gl
