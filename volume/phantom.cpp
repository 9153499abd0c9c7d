#include "volume/phantom.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace dc::volume {
namespace {

// Approximate signed distance to an axis-aligned ellipsoid (negative inside), in the units
// of p and r: k0·(k0 − 1)/k1 is exact on the surface and a good bound near it.
double ellipsoidDistance(const glm::dvec3& p, const glm::dvec3& c, const glm::dvec3& r) {
  glm::dvec3 q = p - c;
  double k0 = glm::length(q / r);
  double k1 = glm::length(q / (r * r));
  if (k1 < 1e-12) return -std::min({r.x, r.y, r.z});
  return k0 * (k0 - 1.0) / k1;
}

// Fraction of a voxel of width h inside a surface at signed distance d (linear ramp).
double coverage(double d, double h) {
  return std::clamp(0.5 - d / h, 0.0, 1.0);
}

struct Ellipsoid {
  glm::dvec3 centre, radii;
  double value;
};

}  // namespace

Result<Phantom> makeHeadPhantom(const Dims& dims) {
  auto vol = Volume::allocate(dims, ScalarType::kI16, "head phantom");
  if (!vol) return std::unexpected(vol.error());
  Phantom ph{std::move(*vol), {}, {}};
  ph.volume.setSpacingOrigin(glm::dvec3(1.0));
  ph.volume.setPhantom(true);

  // Layers painted in order, each over the previous (unit-cube coordinates).
  const std::array<Ellipsoid, 6> layers{{
      {{0.5, 0.5, 0.5}, {0.42, 0.46, 0.40}, kPhantomSkinHu},
      {{0.5, 0.5, 0.5}, {0.39, 0.43, 0.37}, kPhantomBoneHu},
      {{0.5, 0.5, 0.5}, {0.35, 0.39, 0.33}, kPhantomBrainHu},
      {{0.44, 0.52, 0.5}, {0.04, 0.12, 0.06}, kPhantomVentricleHu},
      {{0.56, 0.52, 0.5}, {0.04, 0.12, 0.06}, kPhantomVentricleHu},
      {{0.5, 0.2, 0.5}, {0.05, 0.03, 0.04}, kPhantomBoneHu},  // a dense nasal ridge
  }};
  // Beads spread over x, y and depth so that each cue condition has something to find.
  ph.featuresUnit = {{0.35, 0.40, 0.30}, {0.62, 0.35, 0.45}, {0.50, 0.62, 0.62},
                     {0.30, 0.65, 0.55}, {0.68, 0.60, 0.35}, {0.45, 0.45, 0.70}};
  ph.featureRadiiUnit.assign(ph.featuresUnit.size(), 0.025);

  const glm::dvec3 n(dims[0], dims[1], dims[2]);
  const glm::dvec3 h3 = 1.0 / n;
  auto out = ph.volume.voxels<std::int16_t>();
  for (std::int64_t k = 0; k < dims[2]; ++k) {
    for (std::int64_t j = 0; j < dims[1]; ++j) {
      for (std::int64_t i = 0; i < dims[0]; ++i) {
        glm::dvec3 p = ph.volume.unitFromVoxel(glm::dvec3(i, j, k));
        double value = kPhantomAirHu;
        for (const auto& e : layers) {
          // Distances are measured in unit coordinates; the ramp width is the voxel size
          // along the axis that dominates the surface normal there, approximated by the max.
          double d = ellipsoidDistance(p, e.centre, e.radii);
          double m = coverage(d, std::max({h3.x, h3.y, h3.z}));
          value += m * (e.value - value);
        }
        for (std::size_t b = 0; b < ph.featuresUnit.size(); ++b) {
          double d = glm::length(p - ph.featuresUnit[b]) - ph.featureRadiiUnit[b];
          double m = coverage(d, std::max({h3.x, h3.y, h3.z}));
          value += m * (kPhantomBeadHu - value);
        }
        out[ph.volume.index(i, j, k)] = static_cast<std::int16_t>(std::lround(value));
      }
    }
  }
  return ph;
}

Result<Phantom> makeBeadsPhantom(const Dims& dims, const glm::dvec3& spacing,
                                 const std::vector<Bead>& beads) {
  if (!(spacing.x > 0 && spacing.y > 0 && spacing.z > 0)) {
    return badInput("beads phantom", "spacing must be positive");
  }
  auto vol = Volume::allocate(dims, ScalarType::kI16, "beads phantom");
  if (!vol) return std::unexpected(vol.error());
  Phantom ph{std::move(*vol), {}, {}};
  ph.volume.setSpacingOrigin(spacing);
  ph.volume.setPhantom(true);
  const glm::dvec3 n(dims[0], dims[1], dims[2]);
  const glm::dvec3 extent = n * spacing;
  for (const auto& b : beads) {
    if (!(b.radiusWorld > 0)) return badInput("beads phantom", "bead radius must be positive");
    glm::dvec3 voxel = b.centreWorld / spacing;
    ph.featuresUnit.push_back(ph.volume.unitFromVoxel(voxel));
    ph.featureRadiiUnit.push_back(b.radiusWorld / std::max({extent.x, extent.y, extent.z}));
  }
  const double h = std::max({spacing.x, spacing.y, spacing.z});
  auto out = ph.volume.voxels<std::int16_t>();
  for (std::int64_t k = 0; k < dims[2]; ++k) {
    for (std::int64_t j = 0; j < dims[1]; ++j) {
      for (std::int64_t i = 0; i < dims[0]; ++i) {
        glm::dvec3 p = glm::dvec3(i, j, k) * spacing;
        double value = 0.0;
        for (const auto& b : beads) {
          double d = glm::length(p - b.centreWorld) - b.radiusWorld;
          value = std::max(value, coverage(d, h) * b.value);
        }
        out[ph.volume.index(i, j, k)] = static_cast<std::int16_t>(std::lround(value));
      }
    }
  }
  return ph;
}

Result<Volume> withTargetBead(const Volume& phantom, const glm::dvec3& centreUnit,
                              double radiusUnit) {
  if (phantom.type() != ScalarType::kI16)
    return badInput("target bead", "only the built-in (i16) phantoms can show a target bead");
  if (!(radiusUnit > 0)) return badInput("target bead", "the bead radius must be positive");
  Volume out = phantom.clone();
  out.setScaling(out.scaling());  // drops the value range cached by the clone: it grows here
  const Dims& dims = out.dims();
  const double h = 1.0 / static_cast<double>(std::min({dims[0], dims[1], dims[2]}));
  auto v = out.voxels<std::int16_t>();
  // Only the voxels of the bead's box (and one voxel of edge) can change.
  std::array<std::int64_t, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    const double n = static_cast<double>(dims[a]);
    lo[a] = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::floor((centreUnit[a] - radiusUnit - h) * n)) - 1, 0,
        dims[a] - 1);
    hi[a] = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::ceil((centreUnit[a] + radiusUnit + h) * n)) + 1, 0,
        dims[a] - 1);
  }
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
        const glm::dvec3 p = out.unitFromVoxel(glm::dvec3(i, j, k));
        const double m = coverage(glm::length(p - centreUnit) - radiusUnit, h);
        if (m <= 0) continue;
        auto& cell = v[out.index(i, j, k)];
        const double value = cell + m * (kPhantomTargetBeadHu - cell);
        cell = static_cast<std::int16_t>(std::lround(value));
      }
    }
  }
  return out;
}

}  // namespace dc::volume
