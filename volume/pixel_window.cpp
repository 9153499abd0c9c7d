#include "volume/pixel_window.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dc::volume {

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect sphereFootprint(const Camera& camera, const glm::dvec3& centre, double radius) {
  const PixelRect whole{0, 0, camera.width, camera.height};
  if (!(radius > 0.0) || camera.width <= 0 || camera.height <= 0) return {};
  if (!std::isfinite(radius) || !std::isfinite(glm::dot(centre, centre))) return whole;
  const glm::dvec3 c(camera.cameraFromWorld * glm::dvec4(centre, 1.0));
  const bool ortho = camera.isOrthographic();
  // A perspective projection is only monotone in front of the eye's plane; a sphere reaching
  // it (or closer than rounding can tell) may cover any pixel.
  if (!ortho && -c.z + radius < 0.0) return {};  // wholly behind the eye: no ray reaches it
  if (!ortho && -c.z - radius <= 1e-9 * std::max(radius, std::abs(c.z))) return whole;
  // The projection of a box holding the sphere holds the sphere's projection (convex, in front
  // of the eye), and the box's projection is the hull of its corners'.
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p = c + radius * glm::dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    const glm::dvec4 clip = camera.clipFromCamera * glm::dvec4(p, 1.0);
    if (!(std::abs(clip.w) > 0.0)) return whole;
    const double x = (clip.x / clip.w + 1.0) * 0.5 * camera.width;
    const double y = (1.0 - clip.y / clip.w) * 0.5 * camera.height;
    lo[0] = std::min(lo[0], x);
    hi[0] = std::max(hi[0], x);
    lo[1] = std::min(lo[1], y);
    hi[1] = std::max(hi[1], y);
  }
  if (!std::isfinite(lo[0] + lo[1] + hi[0] + hi[1])) return whole;
  // Pixel p's ray passes through p + ½: take every pixel within one of the projected box.
  const auto clampTo = [](double v, int n) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n)));
  };
  PixelRect r{clampTo(std::floor(lo[0]) - 1.0, camera.width),
              clampTo(std::floor(lo[1]) - 1.0, camera.height),
              clampTo(std::ceil(hi[0]) + 1.0, camera.width),
              clampTo(std::ceil(hi[1]) + 1.0, camera.height)};
  return r.empty() ? PixelRect{} : r;
}

Camera cropCamera(const Camera& full, glm::ivec2 origin, glm::ivec2 size, double farDist) {
  // The window's edges in normalised device coordinates, mapped to [−1, 1] in clip space.
  const double xl = 2.0 * origin.x / full.width - 1.0;
  const double xr = 2.0 * (origin.x + size.x) / full.width - 1.0;
  const double yt = 1.0 - 2.0 * origin.y / full.height;
  const double yb = 1.0 - 2.0 * (origin.y + size.y) / full.height;
  glm::dmat4 windowFromClip(1.0);
  windowFromClip[0][0] = 2.0 / (xr - xl);
  windowFromClip[3][0] = -(xr + xl) / (xr - xl);
  windowFromClip[1][1] = 2.0 / (yt - yb);
  windowFromClip[3][1] = -(yt + yb) / (yt - yb);
  Camera c = full;
  c.width = size.x;
  c.height = size.y;
  glm::dmat4 proj = full.clipFromCamera;
  if (farDist > 0 && !full.isOrthographic()) {
    // glFrustum's depth row: m22 = −(f + n)/(f − n), m32 = −2·f·n/(f − n).
    const double n = proj[3][2] / (proj[2][2] - 1.0);
    const double f = std::max(farDist, n * (1 + 1e-9));
    proj[2][2] = -(f + n) / (f - n);
    proj[3][2] = -2.0 * f * n / (f - n);
  }
  c.clipFromCamera = windowFromClip * proj;
  return c;
}

}  // namespace dc::volume
