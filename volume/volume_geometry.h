// Checks and conversions of voxel geometry shared by the readers: absurd spacings and
// degenerate transforms are bad input, and patient frames are brought to one convention.
#pragma once

#include <string_view>

#include <glm/glm.hpp>

#include "volume/base/result.h"

namespace dc::volume {

// Every component finite and > 0 (the message names the field and the file's line).
[[nodiscard]] Result<void> checkSpacing(const glm::dvec3& spacing, std::string_view file,
                                        std::string_view field, int line = 0);
// Finite, with non-zero, non-coplanar axis columns (|det| relative to column lengths).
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
