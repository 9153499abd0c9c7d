// The 3D cursor and placed markers (seed 004 §5.2.6, §5.3.3): a small sphere in the scene,
// moved in x/y with the mouse and in depth with the wheel or keys, drawn into each eye at
// its own projection (so with the right disparity) and composited into the volume at its
// depth: the part of a translucent volume in front of it covers it, the part behind does not.
// Only the rays under the cursor are cast again; the volume image is never re-rendered.
#pragma once

#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "viewer/eye_renderer.h"
#include "viewer/stereo_camera.h"
#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::viewer {

struct CursorStyle {
  double radiusMm = 2.5;  // on the screen plane; nearer looks bigger (perspective)
  glm::vec3 colour{1.0f, 0.85f, 0.1f};
  float opacity = 1.0f;
};

// Draws a sphere-like disc at `world` into an eye image rendered by `renderer` with `camera`
// and shifted by panPx (the on-axis pan). Returns the rays cast (0 when it is off-screen).
[[nodiscard]] Result<std::int64_t> drawCursor(const EyeRenderer& renderer,
                                              const volume::Camera& camera, int panPx,
                                              const glm::dvec3& world, const CursorStyle& style,
                                              double pixelsPerMm, double viewingDistanceMm,
                                              volume::Image& eyeImage);

// The same over another renderer's volume: `front` gives what lies in front of a camera depth
// over a window of the eye's own pixels (as EyeRenderer::frontLayer does for the ray caster).
using FrontLayerSource = std::function<Result<FrontLayer>(
    const volume::Camera& camera, glm::ivec2 origin, glm::ivec2 size, double depthLimit)>;
[[nodiscard]] Result<std::int64_t> drawCursor(const FrontLayerSource& front,
                                              const volume::Camera& camera, int panPx,
                                              const glm::dvec3& world, const CursorStyle& style,
                                              double pixelsPerMm, double viewingDistanceMm,
                                              volume::Image& eyeImage);

// drawCursor in two halves, so that the front layer can be made elsewhere (a live worker) and
// drawn later: the layer a sprite at `world` needs (size 0 when it is off-screen), and the
// sprite drawn over a layer made for the same camera, point and style.
[[nodiscard]] Result<FrontLayer> cursorFrontLayer(const FrontLayerSource& front,
                                                  const volume::Camera& camera, int panPx,
                                                  const glm::dvec3& world, const CursorStyle& style,
                                                  double pixelsPerMm, double viewingDistanceMm,
                                                  int width, int height);
void drawCursorOver(const FrontLayer& front, const volume::Camera& camera, int panPx,
                    const glm::dvec3& world, const CursorStyle& style, double pixelsPerMm,
                    double viewingDistanceMm, volume::Image& eyeImage);

// The pixel rectangle (x0, y0, x1, y1) drawCursor may change; empty (x0 >= x1) off-screen.
[[nodiscard]] glm::ivec4 cursorWindow(const volume::Camera& camera, int panPx,
                                      const glm::dvec3& world, const CursorStyle& style,
                                      double pixelsPerMm, double viewingDistanceMm, int width,
                                      int height);

// Cursor state and its input mapping, in world coordinates of the scene (so it stays on the
// data while the scene rocks) with display-space moves.
class Cursor3D {
 public:
  explicit Cursor3D(const glm::dvec3& world = glm::dvec3(0)) : world_(world) {}

  [[nodiscard]] const glm::dvec3& world() const { return world_; }
  void setWorld(const glm::dvec3& w) { world_ = w; }
  // Keeps the cursor's display depth and puts it under pixel `px` of `eye` (pan included).
  void moveToPixel(const StereoRig& rig, Eye eye, const glm::dvec2& px);
  // Moves it along the display z axis (into the screen for positive mm): wheel and keys.
  void moveDepth(const StereoRig& rig, double mm);
  // Places a marker at the cursor and returns its position.
  glm::dvec3 confirm();
  [[nodiscard]] const std::vector<glm::dvec3>& markers() const { return markers_; }
  void clearMarkers() { markers_.clear(); }

 private:
  glm::dvec3 world_;
  std::vector<glm::dvec3> markers_;
};

}  // namespace dc::viewer
