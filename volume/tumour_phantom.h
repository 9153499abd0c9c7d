// Seed 003's test data with a known answer: a synthetic PET "tumour" on the grid of the head
// phantom (or any anatomical volume), a bright sphere inside the brain behind the skull, so
// that its visibility before and after the modulation can be checked against a fine reference.
#pragma once

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/volume.h"

namespace dc::volume {

// Where the tumour sits in the head phantom's unit cube: inside the brain, clear of the beads
// and the ventricles, behind the skull seen from +z.
inline constexpr glm::dvec3 kTumourCentreUnit{0.6, 0.36, 0.62};
inline constexpr double kTumourRadiusUnit = 0.08;
inline constexpr double kTumourPeak = 1000.0;  // functional value inside (0 outside)

// A float volume on `anatomy`'s grid (same dims and worldFromVoxel): kTumourPeak inside the
// sphere (radius in unit-cube coordinates along the largest edge), 0 outside, anti-aliased
// over one voxel.
[[nodiscard]] Result<Volume> makeTumourPet(const Volume& anatomy,
                                           const glm::dvec3& centreUnit = kTumourCentreUnit,
                                           double radiusUnit = kTumourRadiusUnit);

}  // namespace dc::volume
