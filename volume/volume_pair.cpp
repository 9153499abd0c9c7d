#include "volume/volume_pair.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volume/base/format.h"

namespace dc::volume {
namespace {

bool sameGrid(const Volume& a, const Volume& b) {
  if (a.dims() != b.dims()) return false;
  const auto box = a.worldBounds();
  const double scale = std::max(glm::length(box[1] - box[0]), 1e-30);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::abs(a.worldFromVoxel()[c][r] - b.worldFromVoxel()[c][r]) > 1e-6 * scale)
        return false;
  return true;
}

std::string dimsText(const Volume& v) {
  return strf("%lldx%lldx%lld", static_cast<long long>(v.dims()[0]),
              static_cast<long long>(v.dims()[1]), static_cast<long long>(v.dims()[2]));
}

}  // namespace

VolumePair::Sampler VolumePair::makeSampler(const Volume& v) {
  switch (v.type()) {
    case ScalarType::kU8:
      return VoxelSampler<std::uint8_t>(v);
    case ScalarType::kI16:
      return VoxelSampler<std::int16_t>(v);
    case ScalarType::kU16:
      return VoxelSampler<std::uint16_t>(v);
    case ScalarType::kF32:
      break;
  }
  return VoxelSampler<float>(v);
}

VolumePair::VolumePair(const Volume& first, const Volume& second, PairGrid grid, double overlap)
    : first_(&first),
      second_(&second),
      grid_(grid),
      overlap_(overlap),
      sampler_(makeSampler(second)),
      secondVoxelFromWorld_(glm::inverse(second.worldFromVoxel())),
      hi_(glm::vec3(static_cast<float>(second.dims()[0]), static_cast<float>(second.dims()[1]),
                    static_cast<float>(second.dims()[2])) -
          0.5f),
      slope_(static_cast<float>(second.scaling().slope)),
      intercept_(static_cast<float>(second.scaling().intercept)) {}

Result<VolumePair> VolumePair::make(const Volume& first, const Volume& second,
                                    std::string_view firstName, std::string_view secondName,
                                    bool requireSameGrid) {
  if (first.empty()) return badInput(firstName, "the volume holds no voxels");
  if (second.empty()) return badInput(secondName, "the volume holds no voxels");
  if (sameGrid(first, second)) return VolumePair(first, second, PairGrid::kSame, 1.0);
  if (requireSameGrid)
    return badInput(secondName, strf("its grid (%s) differs from %s's (%s); the two volumes "
                                     "must share one grid here",
                                     dimsText(second).c_str(), std::string(firstName).c_str(),
                                     dimsText(first).c_str()));
  const auto a = first.worldBounds(), b = second.worldBounds();
  double shared = 1.0, own = 1.0;
  for (int k = 0; k < 3; ++k) {
    shared *= std::max(0.0, std::min(a[1][k], b[1][k]) - std::max(a[0][k], b[0][k]));
    own *= a[1][k] - a[0][k];
  }
  if (!(shared > 0.0))
    return badInput(secondName, strf("its world box [%g %g %g]..[%g %g %g] does not overlap %s's "
                                     "[%g %g %g]..[%g %g %g]; the volumes are not co-registered",
                                     b[0].x, b[0].y, b[0].z, b[1].x, b[1].y, b[1].z,
                                     std::string(firstName).c_str(), a[0].x, a[0].y, a[0].z, a[1].x,
                                     a[1].y, a[1].z));
  return VolumePair(first, second, PairGrid::kResampled, own > 0.0 ? shared / own : 0.0);
}

float VolumePair::secondValue(const glm::vec3& firstVoxel, const glm::vec3& world) const {
  glm::vec3 p = firstVoxel;
  if (grid_ == PairGrid::kResampled) {
    p = glm::vec3(secondVoxelFromWorld_ * glm::vec4(world, 1.0f));
    if (!(p.x >= -0.5f && p.y >= -0.5f && p.z >= -0.5f && p.x <= hi_.x && p.y <= hi_.y &&
          p.z <= hi_.z))
      return std::numeric_limits<float>::quiet_NaN();
  }
  const float stored = std::visit([&](const auto& s) { return s.sample(p); }, sampler_);
  return stored * slope_ + intercept_;
}

}  // namespace dc::volume
