// Checks and conversions of voxel geometry shared by the readers: absurd spacings and
// degenerate transforms are bad input, and patient frames are brought to one convention.
#pragma once

#include <string_view>

#include <glm/glm.hpp>

#include "volume/base/result.h"

namespace dc::volume {

// Voxel sizes outside [kMinSpacing, kMaxSpacing] (mm) and origins farther than
// kMaxOriginMagnitude from 0 are refused as bad input: no scanner makes them, and downstream
// arithmetic (bounds, camera fits, ray steps) would overflow or underflow.
inline constexpr double kMinSpacing = 1e-6, kMaxSpacing = 1e6;
inline constexpr double kMaxOriginMagnitude = 1e9;

// Every component finite and in [kMinSpacing, kMaxSpacing] (the message names the field and
// the file's line).
[[nodiscard]] Result<void> checkSpacing(const glm::dvec3& spacing, std::string_view file,
                                        std::string_view field, int line = 0);
// Finite, with non-coplanar axis columns (|det| relative to column lengths) of lengths in
// [kMinSpacing, kMaxSpacing] and an origin within ±kMaxOriginMagnitude.
[[nodiscard]] Result<void> checkWorldFromVoxel(const glm::dmat4& worldFromVoxel,
                                               std::string_view file, std::string_view field,
                                               int line = 0);

// worldFromVoxel = translate(origin) · [axes columns] (axes already carry the spacing).
[[nodiscard]] glm::dmat4 worldFromAxes(const glm::dvec3& axisI, const glm::dvec3& axisJ,
                                       const glm::dvec3& axisK, const glm::dvec3& origin);

// Our world frame is RAS (NIfTI's): x to the right, y anterior, z superior. DICOM, NRRD
// "left-posterior-superior" and MetaImage use LPS; this flips x and y (its own inverse).
[[nodiscard]] glm::dmat4 rasFromLps(const glm::dmat4& lpsFromVoxel);

// Keeps each axis direction and sets its length to spacing (the --spacing override).
[[nodiscard]] glm::dmat4 withSpacing(const glm::dmat4& worldFromVoxel, const glm::dvec3& spacing);

}  // namespace dc::volume
