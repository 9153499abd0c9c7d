#include "volume/depth_cues.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dc::volume {

double cameraDepth(const Camera& camera, const glm::dvec3& world) {
  return -(camera.cameraFromWorld * glm::dvec4(world, 1.0)).z;
}

glm::dvec2 depthCueRange(const Camera& camera, const Volume& volume, const DepthCueSettings& cue) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const Dims& d = volume.dims();
  for (int c = 0; c < 8; ++c) {
    const glm::dvec4 v((c & 1) ? d[0] - 0.5 : -0.5, (c & 2) ? d[1] - 0.5 : -0.5,
                       (c & 4) ? d[2] - 0.5 : -0.5, 1.0);
    const double z = cameraDepth(camera, glm::dvec3(volume.worldFromVoxel() * v));
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  lo = std::max(lo, 0.0);
  if (cue.nearDepth) lo = *cue.nearDepth;
  if (cue.farDepth) hi = *cue.farDepth;
  if (!(hi > lo)) hi = lo + std::max(1e-9, std::abs(lo) * 1e-9);
  return {lo, hi};
}

DepthCueShader::DepthCueShader(const DepthCueSettings& cue, const glm::dvec2& range)
    : cue_(cue.cue), strength_(std::clamp(cue.strength, 0.0, 1.0)) {
  near_ = static_cast<float>(range.x);
  scale_ = static_cast<float>(kMax / (range.y - range.x));
  for (int i = 0; i < kSize; ++i) lut_[i] = glm::vec3(factor(i / kMax));
}

glm::dvec3 DepthCueShader::factor(double t) const {
  t = std::clamp(t, 0.0, 1.0);
  switch (cue_) {
    case DepthCue::kNone:
      break;
    case DepthCue::kChromo:  // seed 004 §5.2.5: colour modulated by a red→violet ramp
      return glm::mix(glm::dvec3(1.0), depthCueSpectrum(t), strength_);
    case DepthCue::kAtmos:  // darkening with depth
      return glm::dvec3(1.0 - strength_ * t);
  }
  return glm::dvec3(1.0);
}

}  // namespace dc::volume
