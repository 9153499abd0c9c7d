#include "volume/tumour_phantom.h"

#include <algorithm>
#include <cmath>

namespace dc::volume {

Result<Volume> makeTumourPet(const Volume& anatomy, const glm::dvec3& centreUnit,
                             double radiusUnit) {
  auto pet = Volume::allocate(anatomy.dims(), ScalarType::kF32, "synthetic PET tumour");
  if (!pet) return std::unexpected(pet.error());
  pet->setWorldFromVoxel(anatomy.worldFromVoxel());
  const auto box = anatomy.worldBounds();
  const glm::dvec3 edge = box[1] - box[0];
  const double radius = radiusUnit * std::max({edge.x, edge.y, edge.z});
  const glm::dvec3 centre(anatomy.worldFromVoxel() *
                          glm::dvec4(anatomy.voxelFromUnit(centreUnit), 1.0));
  const glm::dvec3 s = anatomy.spacing();
  const double ramp = std::max({s.x, s.y, s.z});
  const glm::dmat4& worldFromVoxel = anatomy.worldFromVoxel();
  auto out = pet->voxels<float>();
  const Dims& d = anatomy.dims();
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const glm::dvec3 w(worldFromVoxel * glm::dvec4(i, j, k, 1.0));
        const double inside = std::clamp(0.5 - (glm::length(w - centre) - radius) / ramp, 0.0, 1.0);
        out[pet->index(i, j, k)] = static_cast<float>(kTumourPeak * inside);
      }
  return pet;
}

}  // namespace dc::volume
