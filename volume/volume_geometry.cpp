#include "volume/volume_geometry.h"

#include <cmath>

#include "volume/base/format.h"

namespace dc::volume {

Result<void> checkSpacing(const glm::dvec3& s, std::string_view file, std::string_view field,
                          int line) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(s[a]) || s[a] <= 0.0) {
      return badInput(file,
                      strf("%.*s must be finite and positive, not %g %g %g", (int)field.size(),
                           field.data(), s.x, s.y, s.z),
                      line);
    }
    if (s[a] < kMinSpacing || s[a] > kMaxSpacing) {
      return badInput(file,
                      strf("%.*s %g %g %g is outside [%g, %g] per axis", (int)field.size(),
                           field.data(), s.x, s.y, s.z, kMinSpacing, kMaxSpacing),
                      line);
    }
  }
  return {};
}

Result<void> checkWorldFromVoxel(const glm::dmat4& m, std::string_view file, std::string_view field,
                                 int line) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) {
        return badInput(file, strf("%.*s has a non-finite entry", (int)field.size(), field.data()),
                        line);
      }
    }
  }
  const glm::dvec3 a(m[0]), b(m[1]), c(m[2]);
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  if (!(la > 0.0) || !(lb > 0.0) || !(lc > 0.0)) {
    return badInput(file,
                    strf("%.*s gives a voxel axis of zero length", (int)field.size(), field.data()),
                    line);
  }
  for (double l : {la, lb, lc}) {
    if (l < kMinSpacing || l > kMaxSpacing) {
      return badInput(file,
                      strf("%.*s gives a voxel axis of length %g, outside [%g, %g]",
                           (int)field.size(), field.data(), l, kMinSpacing, kMaxSpacing),
                      line);
    }
  }
  for (int r = 0; r < 3; ++r) {
    if (std::fabs(m[3][r]) > kMaxOriginMagnitude) {
      return badInput(file,
                      strf("%.*s puts the origin at %g %g %g, beyond ±%g", (int)field.size(),
                           field.data(), m[3][0], m[3][1], m[3][2], kMaxOriginMagnitude),
                      line);
    }
  }
  const double det = glm::dot(a, glm::cross(b, c)) / (la * lb * lc);
  if (!(std::fabs(det) > 1e-6)) {
    return badInput(
        file,
        strf("%.*s gives voxel axes that are (nearly) coplanar", (int)field.size(), field.data()),
        line);
  }
  return {};
}

glm::dmat4 worldFromAxes(const glm::dvec3& axisI, const glm::dvec3& axisJ, const glm::dvec3& axisK,
                         const glm::dvec3& origin) {
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(axisI, 0.0);
  m[1] = glm::dvec4(axisJ, 0.0);
  m[2] = glm::dvec4(axisK, 0.0);
  m[3] = glm::dvec4(origin, 1.0);
  return m;
}

glm::dmat4 rasFromLps(const glm::dmat4& lpsFromVoxel) {
  glm::dmat4 m = lpsFromVoxel;
  for (int c = 0; c < 4; ++c) {
    m[c][0] = -m[c][0];
    m[c][1] = -m[c][1];
  }
  return m;
}

glm::dmat4 withSpacing(const glm::dmat4& worldFromVoxel, const glm::dvec3& spacing) {
  glm::dmat4 m = worldFromVoxel;
  for (int a = 0; a < 3; ++a) {
    const glm::dvec3 col(m[a]);
    const double len = glm::length(col);
    glm::dvec3 dir = len > 0.0 ? col / len : glm::dvec3(0.0);
    if (len == 0.0) dir[a] = 1.0;
    m[a] = glm::dvec4(dir * spacing[a], 0.0);
  }
  return m;
}

}  // namespace dc::volume
