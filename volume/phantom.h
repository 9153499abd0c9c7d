// Built-in, deterministic phantoms: the embedded default data for the demo and the tests.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "volume/volume.h"

namespace dc::volume {

// Values of the head phantom, in Hounsfield-like units (stored as i16, scaling identity).
inline constexpr double kPhantomAirHu = -1000.0;
inline constexpr double kPhantomSkinHu = 20.0;
inline constexpr double kPhantomBoneHu = 1200.0;
inline constexpr double kPhantomBrainHu = 40.0;
inline constexpr double kPhantomVentricleHu = 5.0;
inline constexpr double kPhantomBeadHu = 2500.0;
// A bead drawn distinct as a trial's target: a value below air that no tissue has, so that a
// transfer function can colour it alone (its edge blends only with the all but clear tissues
// below 40, never through the bone and bead values whose colours others have).
inline constexpr double kPhantomTargetBeadHu = -3000.0;

struct Phantom {
  Volume volume;
  // Bead centres in unit-cube coordinates (see Volume::unitFromVoxel): the feature points.
  std::vector<glm::dvec3> featuresUnit;
  std::vector<double> featureRadiiUnit;
};

// A head: skin, a skull shell, soft tissue with two ventricles, and six small dense beads at
// known positions spread in depth. Edges are anti-aliased over one voxel so that renderings
// converge as the sampling gets finer. Spacing 1 mm, origin at voxel 0. dims must be ≥ 1.
[[nodiscard]] Result<Phantom> makeHeadPhantom(const Dims& dims);

struct Bead {
  glm::dvec3 centreWorld;  // mm
  double radiusWorld;      // mm
  double value = 1000.0;
};

// Spheres on an empty (0) background, i16, with the given voxel spacing; origin at voxel 0.
[[nodiscard]] Result<Phantom> makeBeadsPhantom(const Dims& dims, const glm::dvec3& spacing,
                                               const std::vector<Bead>& beads);

// A copy of an i16 phantom with the bead at centreUnit (radius in unit-cube coordinates, as
// Phantom::featureRadiiUnit) repainted at kPhantomTargetBeadHu with the same anti-aliased edge.
[[nodiscard]] Result<Volume> withTargetBead(const Volume& phantom, const glm::dvec3& centreUnit,
                                            double radiusUnit);

}  // namespace dc::volume
