// Pixel windows of an image: the conservative screen footprint of a bounded region (what a
// technique whose effect is confined to a sphere can change, e.g. seed 000's double cone or
// seed 001's probe) and a camera that casts only a window's rays, the same rays through the
// same pixel centres as the full camera.
#pragma once

#include <glm/glm.hpp>

#include "volume/camera.h"

namespace dc::volume {

// Pixels [x0, x1) × [y0, y1) of an image (top-left origin, as Camera's pixels).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
  [[nodiscard]] int width() const { return empty() ? 0 : x1 - x0; }
  [[nodiscard]] int height() const { return empty() ? 0 : y1 - y0; }
  [[nodiscard]] long long area() const { return static_cast<long long>(width()) * height(); }
  [[nodiscard]] bool contains(int px, int py) const {
    return px >= x0 && px < x1 && py >= y0 && py < y1;
  }
  bool operator==(const PixelRect&) const = default;
};

// The smallest rectangle holding both (an empty one adds nothing).
[[nodiscard]] PixelRect unite(const PixelRect& a, const PixelRect& b);

// Every pixel whose centre ray can pass through the sphere (world centre and radius), clipped
// to the image: a conservative bound (a pixel's margin around the projected box of the sphere).
// The whole image when the sphere reaches the eye's plane (a camera inside or beside the
// region), empty when the sphere is off-screen or the radius is not positive.
[[nodiscard]] PixelRect sphereFootprint(const Camera& camera, const glm::dvec3& centre,
                                        double radius);

// A camera that sees only the pixel window [origin, origin + size) of `full`, with the same
// rays through the same pixel centres; farDist > 0 moves its far plane (perspective only),
// which ends the ray caster's rays there.
[[nodiscard]] Camera cropCamera(const Camera& full, glm::ivec2 origin, glm::ivec2 size,
                                double farDist = 0);

}  // namespace dc::volume
