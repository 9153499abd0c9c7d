// Three orthogonal slices through a volume side by side: a quick look at any data set.
#pragma once

#include <glm/glm.hpp>

#include "volume/image.h"
#include "volume/volume.h"
#include "volume/window.h"

namespace dc::volume {

// Axial (xy at z), coronal (xz at y) and sagittal (yz at x) slices through the voxel `at`,
// windowed to grey, in one row. Each panel is resampled to square pixels using the spacing.
[[nodiscard]] Image orthogonalSlices(const Volume& volume, const glm::ivec3& at,
                                     const Window& window, int panelSize = 256);

}  // namespace dc::volume
