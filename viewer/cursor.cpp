#include "viewer/cursor.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace dc::viewer {
using namespace dc::volume;
namespace {

// Colour of the cursor disc at normalised radius q ∈ [0, 1]: lit like a sphere seen from the
// eye, with a dark rim so it stays visible on bright and dark data alike.
glm::vec3 discColour(const CursorStyle& style, double q, double radiusPx) {
  if (q * radiusPx > radiusPx - 1.25) return style.colour * 0.2f;
  const float shade = 0.55f + 0.45f * static_cast<float>(std::sqrt(std::max(0.0, 1.0 - q * q)));
  return style.colour * shade;
}

}  // namespace

namespace {

struct Sprite {
  double cx = 0, cy = 0, r = 0, depth = 0;
  glm::ivec4 window{0};
};

std::optional<Sprite> sprite(const Camera& camera, int panPx, const glm::dvec3& world,
                             const CursorStyle& style, double pixelsPerMm, double viewingDistanceMm,
                             int width, int height) {
  const glm::dvec3 p = camera.pixelFromWorld(world);
  if (!(p.z > 0) || !std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  Sprite s;
  s.cx = p.x + panPx;
  s.cy = p.y;
  s.depth = p.z;
  // Its size on the screen plane scales with d/depth: nearer looks bigger.
  s.r = std::clamp(style.radiusMm * viewingDistanceMm / p.z * pixelsPerMm, 1.5, 200.0);
  if (!(std::abs(s.cx) < 1e6 && std::abs(s.cy) < 1e6)) return std::nullopt;
  s.window = glm::ivec4(std::max(0, static_cast<int>(std::floor(s.cx - s.r - 1))),
                        std::max(0, static_cast<int>(std::floor(s.cy - s.r - 1))),
                        std::min(width, static_cast<int>(std::ceil(s.cx + s.r + 1))),
                        std::min(height, static_cast<int>(std::ceil(s.cy + s.r + 1))));
  if (s.window.x >= s.window.z || s.window.y >= s.window.w) return std::nullopt;
  return s;
}

}  // namespace

glm::ivec4 cursorWindow(const Camera& camera, int panPx, const glm::dvec3& world,
                        const CursorStyle& style, double pixelsPerMm, double viewingDistanceMm,
                        int width, int height) {
  auto s = sprite(camera, panPx, world, style, pixelsPerMm, viewingDistanceMm, width, height);
  return s ? s->window : glm::ivec4(0);
}

Result<std::int64_t> drawCursor(const EyeRenderer& renderer, const Camera& camera, int panPx,
                                const glm::dvec3& world, const CursorStyle& style,
                                double pixelsPerMm, double viewingDistanceMm, Image& eyeImage) {
  const FrontLayerSource front = [&renderer](const Camera& c, glm::ivec2 origin, glm::ivec2 size,
                                             double depthLimit) {
    return renderer.frontLayer(c, origin, size, depthLimit);
  };
  return drawCursor(front, camera, panPx, world, style, pixelsPerMm, viewingDistanceMm, eyeImage);
}

Result<FrontLayer> cursorFrontLayer(const FrontLayerSource& frontOf, const Camera& camera,
                                    int panPx, const glm::dvec3& world, const CursorStyle& style,
                                    double pixelsPerMm, double viewingDistanceMm, int width,
                                    int height) {
  auto sp = sprite(camera, panPx, world, style, pixelsPerMm, viewingDistanceMm, width, height);
  if (!sp) return FrontLayer{};
  const int x0 = sp->window.x, y0 = sp->window.y, x1 = sp->window.z, y1 = sp->window.w;
  // The volume in front of the cursor's centre over its window, in the eye's own pixels.
  return frontOf(camera, {x0 - panPx, y0}, {x1 - x0, y1 - y0}, sp->depth);
}

void drawCursorOver(const FrontLayer& front, const Camera& camera, int panPx,
                    const glm::dvec3& world, const CursorStyle& style, double pixelsPerMm,
                    double viewingDistanceMm, Image& eyeImage) {
  auto sp = sprite(camera, panPx, world, style, pixelsPerMm, viewingDistanceMm, eyeImage.width,
                   eyeImage.height);
  if (!sp) return;
  const double cx = sp->cx, cy = sp->cy, r = sp->r;
  const int x0 = sp->window.x, y0 = sp->window.y, x1 = sp->window.z, y1 = sp->window.w;
  const int channels = eyeImage.channels;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double rho = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      const float a = static_cast<float>(std::clamp(r + 0.5 - rho, 0.0, 1.0)) * style.opacity;
      if (a <= 0.0f) continue;
      glm::vec4 f(0.0f);
      const glm::ivec2 q = glm::ivec2(x - panPx, y) - front.origin;
      if (q.x >= 0 && q.y >= 0 && q.x < front.size.x && q.y < front.size.y) {
        f = front.accum[static_cast<std::size_t>(q.y) * front.size.x + q.x];
      }
      const glm::vec3 c = discColour(style, std::min(1.0, rho / r), r);
      // Over what lies behind it, under what lies in front: (1 − a)·image + a·(F + T_F·c).
      const glm::vec3 inserted = glm::vec3(f) + (1.0f - f.a) * c;
      for (int k = 0; k < std::min(3, channels); ++k) {
        float& v = eyeImage.at(x, y, k);
        v = (1.0f - a) * v + a * inserted[k];
      }
      if (channels == 4) eyeImage.at(x, y, 3) = 1.0f - (1.0f - a) * (1.0f - eyeImage.at(x, y, 3));
    }
  }
}

Result<std::int64_t> drawCursor(const FrontLayerSource& frontOf, const Camera& camera, int panPx,
                                const glm::dvec3& world, const CursorStyle& style,
                                double pixelsPerMm, double viewingDistanceMm, Image& eyeImage) {
  auto front = cursorFrontLayer(frontOf, camera, panPx, world, style, pixelsPerMm,
                                viewingDistanceMm, eyeImage.width, eyeImage.height);
  if (!front) return std::unexpected(front.error());
  drawCursorOver(*front, camera, panPx, world, style, pixelsPerMm, viewingDistanceMm, eyeImage);
  return front->rays;
}

void Cursor3D::moveToPixel(const StereoRig& rig, Eye eye, const glm::dvec2& px) {
  const glm::dmat4& displayFromWorld = rig.params().displayFromWorld;
  const Camera cam = rig.eyeCamera(eye);
  const Ray ray = cam.rayThroughPixel(px.x - rig.panPixels(eye), px.y);
  const glm::dvec3 o(displayFromWorld * glm::dvec4(ray.origin, 1.0));
  const glm::dvec3 dir(displayFromWorld * glm::dvec4(ray.direction, 0.0));
  if (!(std::abs(dir.z) > 1e-12)) return;
  const double z = rig.displayFromWorld(world_).z;
  const glm::dvec3 hit = o + dir * ((z - o.z) / dir.z);
  world_ = glm::dvec3(glm::inverse(displayFromWorld) * glm::dvec4(hit, 1.0));
}

void Cursor3D::moveDepth(const StereoRig& rig, double mm) {
  const glm::dmat4& displayFromWorld = rig.params().displayFromWorld;
  const glm::dvec3 d = rig.displayFromWorld(world_) + glm::dvec3(0, 0, mm);
  world_ = glm::dvec3(glm::inverse(displayFromWorld) * glm::dvec4(d, 1.0));
}

glm::dvec3 Cursor3D::confirm() {
  markers_.push_back(world_);
  return world_;
}

}  // namespace dc::viewer
