// depthcue bench raycast: the CPU ray caster's error against its own 1/8-voxel reference
// beside the median run time and peak memory, per step, shading and image coverage, on the
// head phantom (8-bit, as in the VTK comparison) and a real CT when one can be read.
#pragma once

#include "study/run/commands.h"
#include "volume/camera.h"
#include "volume/volume.h"

namespace dc::study::cli {

void registerBenchRaycast(Registry& r);

// A camera on the bench's orbit (azimuth 30°, elevation 20°, fov 30°) at the distance where
// the volume's bounding box covers the given fraction of the image.
[[nodiscard]] volume::Camera coverageCamera(const volume::Volume& volume, double coverage,
                                            int width, int height);
// The fraction of pixels whose rays meet the volume's bounding box.
[[nodiscard]] double boxCoverage(const volume::Volume& volume, const volume::Camera& camera,
                                 int grid = 96);

}  // namespace dc::study::cli
