#include "volume/gradients.h"

#include <algorithm>
#include <cmath>
#include <new>

#include "volume/base/format.h"
#include "volume/base/parallel_for.h"

namespace dc::volume {
namespace {

constexpr double kNormalScale = 32767.0;
constexpr double kMagnitudeScale = 65535.0;

// Index-space derivative along one axis at position p of n: central inside, one-sided at
// the ends, zero for n = 1.
template <class T>
double derivative(const T* v, std::int64_t p, std::int64_t n, std::int64_t stride) {
  if (n == 1) return 0.0;
  if (p == 0) return double(v[stride]) - double(v[0]);
  if (p == n - 1) return double(v[0]) - double(v[-stride]);
  return 0.5 * (double(v[stride]) - double(v[-stride]));
}

struct Frame {
  glm::dmat3 worldFromIndexGradient;  // (M⁻¹)ᵀ · slope
};

// Calls f(index, world gradient) for every voxel of slices [z0, z1).
template <class T, class F>
void forEachGradient(std::span<const T> data, const Dims& d, const Frame& frame, std::int64_t z0,
                     std::int64_t z1, F&& f) {
  const std::int64_t sx = 1, sy = d[0], sz = d[0] * d[1];
  for (std::int64_t k = z0; k < z1; ++k) {
    for (std::int64_t j = 0; j < d[1]; ++j) {
      const std::int64_t row = j * sy + k * sz;
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const T* p = data.data() + row + i;
        const glm::dvec3 g(derivative(p, i, d[0], sx), derivative(p, j, d[1], sy),
                           derivative(p, k, d[2], sz));
        f(row + i, frame.worldFromIndexGradient * g);
      }
    }
  }
}

std::int16_t quantiseUnit(double c) {
  return static_cast<std::int16_t>(std::lround(std::clamp(c, -1.0, 1.0) * kNormalScale));
}

}  // namespace

bool Gradients::hasNormal(std::int64_t index) const {
  const auto& g = voxels[static_cast<std::size_t>(index)];
  return g.nx != 0 || g.ny != 0 || g.nz != 0;
}

glm::dvec3 Gradients::normal(std::int64_t index) const {
  const auto& g = voxels[static_cast<std::size_t>(index)];
  const glm::dvec3 n(g.nx, g.ny, g.nz);
  const double len = glm::length(n);
  return len > 0.0 ? n / len : glm::dvec3(0.0);
}

double Gradients::magnitude(std::int64_t index) const {
  return voxels[static_cast<std::size_t>(index)].magnitude / kMagnitudeScale * maxMagnitude;
}

Result<Gradients> computeGradients(const Volume& volume, int threads) {
  if (volume.empty()) return badInput("volume", "no voxels to take gradients of");
  Gradients out;
  out.dims = volume.dims();
  try {
    out.voxels.resize(static_cast<std::size_t>(volume.voxelCount()));
  } catch (const std::bad_alloc&) {
    return ioError("volume", strf("cannot allocate %.1f MiB for gradients",
                                  volume.voxelCount() * 8.0 / 1048576.0));
  }
  const glm::dmat3 linear(volume.worldFromVoxel());
  // A gradient transforms covariantly: ∇_world = (M⁻¹)ᵀ ∇_index; scaled values carry slope.
  const Frame frame{glm::transpose(glm::inverse(linear)) * volume.scaling().slope};
  const Dims d = volume.dims();
  // One slice per chunk; the maximum is exact, so the order of the slices does not matter.
  std::vector<double> maxima(static_cast<std::size_t>(parallelWorkers(d[2], threads)), 0.0);
  visitVoxels(volume, [&](auto data) {
    parallelFor(d[2], threads, [&](std::int64_t z0, std::int64_t z1, int t) {
      double& m = maxima[static_cast<std::size_t>(t)];
      forEachGradient(data, d, frame, z0, z1, [&m](std::int64_t, const glm::dvec3& g) {
        const double len = glm::length(g);
        if (std::isfinite(len)) m = std::max(m, len);
      });
    });
  });
  out.maxMagnitude = *std::max_element(maxima.begin(), maxima.end());
  if (out.maxMagnitude == 0.0) return out;  // constant volume: no normals anywhere
  const double toMagnitude = kMagnitudeScale / out.maxMagnitude;
  visitVoxels(volume, [&](auto data) {
    parallelFor(d[2], threads, [&](std::int64_t z0, std::int64_t z1) {
      forEachGradient(data, d, frame, z0, z1, [&](std::int64_t n, const glm::dvec3& g) {
        const double len = glm::length(g);
        QuantisedGradient q;
        if (len > 0.0 && std::isfinite(len)) {  // NaN/inf neighbours: no normal
          q.nx = quantiseUnit(g.x / len);
          q.ny = quantiseUnit(g.y / len);
          q.nz = quantiseUnit(g.z / len);
          q.magnitude = static_cast<std::uint16_t>(std::lround(len * toMagnitude));
        }
        out.voxels[static_cast<std::size_t>(n)] = q;
      });
    });
  });
  return out;
}

}  // namespace dc::volume
