// The stereo X-ray scene (issue 5 item 6, seed 004 §5.3.3): two radiographs of the LODOX
// scanner at gantry angles θL and θR (or a rocking sequence for the motion cue), with the 3D
// cursor and markers drawn into each image where the LODOX model projects them, so that the
// cursor's depth is seen through its disparity. No 4×4 matrix can do this projection (the
// fan is perspective across the table and parallel along it), so nothing here uses a Camera.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <vector>
#include "viewer/cursor.h"
#include "viewer/motion_cue.h"
#include "viewer/output_mode.h"
#include "viewer/volume_scene.h"
#include "volume/base/result.h"
#include "volume/image.h"
#include "volume/volume.h"
#include "xray/drr.h"
#include "xray/lodox_projection.h"
#include "xray/scanner_geometry.h"
#include "xray/stereo_plan.h"

namespace dc::viewer {

// The trial's target drawn distinct (issue 12's "highlight" cue): the projected disc of a
// sphere tinted in a colour no other feature has, in both eyes of every frame.
struct XrayHighlight {
  glm::dvec3 centreWorld{0};
  double radiusWorld = 1.0;
  glm::vec3 colour{1.0f, 0.1f, 0.08f};
};

struct XraySceneParams {
  double thetaLeftDeg = 0.0, thetaRightDeg = 6.0;
  OutputMode mode = OutputMode::kAnaglyphGrey;
  Cue cue = Cue::kStereo;
  // Motion cue: frames rock over offsets −amplitude..+amplitude about the pair (or about the
  // pair's mid angle when only one image is shown), precomputed once and cycled.
  double rockAmplitudeDeg = 5.0;
  int rockFrames = 9;
  double rockPeriodS = 4.0;  // one sweep forth and back
  xray::DrrOptions drr;
  xray::RadiographMode radiograph = xray::RadiographMode::kDensity;
  // Radiograph values lo..hi shown black..white, the same for every frame (no flicker in
  // the motion cue); absent: percentiles 30 and 99.8 of the object's pixels in all the scene's
  // radiographs (xray/drr.h defaultRadiographWindow).
  std::optional<glm::dvec2> displayWindow;
  double cursorRadiusPx = 4.0;
  glm::vec3 cursorColour{1.0f, 0.85f, 0.1f};
  glm::vec3 markerColour{0.1f, 0.9f, 1.0f};
  std::optional<XrayHighlight> highlight;
};

// One presented moment: the gantry angles of its eyes and their radiographs (RGB grey).
// Motion-only frames hold one image (`left`) at thetaLeftDeg; `right` stays empty.
struct XrayFrame {
  double offsetDeg = 0;
  double thetaLeftDeg = 0, thetaRightDeg = 0;
  volume::Image left, right;
};

class XrayScene {
 public:
  // Radiographs synthesised from the volume (which need not outlive the scene).
  [[nodiscard]] static Result<std::unique_ptr<XrayScene>> fromVolume(const volume::Volume& volume,
                                                                     const xray::ScannerGeometry& g,
                                                                     const XraySceneParams& p);
  // Radiographs from files (already loaded): `images` with their gantry angles. Stereo: two
  // images (left, right); motion: each image is a frame; stereo-motion: frames i and
  // i + framesApart form a pair. World coordinates are the scanner frame here.
  [[nodiscard]] static Result<std::unique_ptr<XrayScene>> fromImages(
      std::vector<volume::Image> images, const std::vector<double>& anglesDeg,
      const xray::ScannerGeometry& g, const XraySceneParams& p, int framesApart = 1);

  [[nodiscard]] int frameCount() const { return static_cast<int>(frames_.size()); }
  [[nodiscard]] const XrayFrame& frame(int i) const { return frames_.at(i); }
  // The frame shown tS seconds into the motion: the sequence runs forth and back (its ends
  // are the sweep's ends), one round trip per rockPeriodS.
  [[nodiscard]] int frameAt(double tS) const;
  [[nodiscard]] const xray::ScannerGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const XraySceneParams& params() const { return p_; }
  // The display window used (given, or the radiographs' range).
  [[nodiscard]] glm::dvec2 displayWindow() const { return window_; }
  // The default window found the radiographs all one grey (no object, or no contrast in it).
  [[nodiscard]] bool degenerateWindow() const { return degenerateWindow_; }
  [[nodiscard]] int eyeWidth() const { return frames_.front().left.width; }
  [[nodiscard]] int eyeHeight() const { return frames_.front().left.height; }
  void setMode(OutputMode m) { p_.mode = m; }
  // Motion-only shows its one image alone.
  [[nodiscard]] OutputMode effectiveMode() const;
  // Radiographs computed so far: all in creation, none when the cursor moves.
  [[nodiscard]] std::int64_t drrRenders() const { return drrRenders_; }

  // World (the volume's mm, or the scanner frame for loaded images) to scanner mm.
  [[nodiscard]] glm::dvec3 scannerFromWorld(const glm::dvec3& world) const;
  [[nodiscard]] glm::dvec3 worldFromScanner(const glm::dvec3& scanner) const;
  // Where a world point lands in each eye of a frame (motion-only: views[0] only is used).
  [[nodiscard]] Result<xray::PairProjection> project(int frameIndex, const glm::dvec3& world) const;

  // The eyes with cursor and markers drawn in (right empty in motion-only).
  [[nodiscard]] Result<void> presentEyes(int frameIndex, const Cursor3D* cursor,
                                         volume::Image& left, volume::Image& right) const;
  // Cursor and markers drawn into the cached eyes, then composed for effectiveMode().
  [[nodiscard]] Result<void> present(int frameIndex, const Cursor3D* cursor,
                                     volume::Image& out) const;
  // Every frame composed without sprites for effectiveMode(): what a presenter caches.
  // Quad-buffer composes nothing (each eye goes to its own buffer: presentEyes).
  [[nodiscard]] Result<std::vector<volume::Image>> composedFrames() const;
  // The cursor and markers as patches over composedFrames()[frameIndex]: only the sprites'
  // window is recomposed (applyPatches over the cached frame gives present()'s image).
  // Not thread-safe (it reuses work buffers).
  [[nodiscard]] Result<void> presentPatches(int frameIndex, const Cursor3D& cursor,
                                            std::vector<ImagePatch>& patches) const;

  // Cursor input in the X-ray model: put the cursor under a pixel of the left (or right) eye
  // (keeping its depth along the fan ray), or move it along the left eye's ray (the left image does
  // not change; the right eye's disparity does).
  [[nodiscard]] Result<void> moveCursorToPixel(int frameIndex, const glm::dvec2& pixel,
                                               Cursor3D& cursor, bool rightEye = false) const;
  [[nodiscard]] Result<void> moveCursorDepth(int frameIndex, double mm, Cursor3D& cursor) const;

 private:
  XrayScene(const xray::ScannerGeometry& g, const XraySceneParams& p) : geometry_(g), p_(p) {}
  [[nodiscard]] Result<void> drawSprites(const XrayFrame& f, const Cursor3D& cursor,
                                         volume::Image& left, volume::Image& right) const;

  xray::ScannerGeometry geometry_;
  XraySceneParams p_;
  glm::dmat4 scannerFromWorld_{1.0}, worldFromScanner_{1.0};
  std::vector<XrayFrame> frames_;
  std::int64_t drrRenders_ = 0;
  glm::dvec2 window_{0, 1};
  bool degenerateWindow_ = false;
  // The frames' radiographs (as made or loaded) to RGB eyes through the display window.
  void finishFrames();
  // Tints p_.highlight's projection into every eye of every frame.
  [[nodiscard]] Result<void> drawHighlight();
  // The eye rectangle (x0, y0, x1, y1) the sprites of a frame may change, clamped.
  [[nodiscard]] Result<glm::ivec4> spriteRegion(const XrayFrame& f, const Cursor3D& cursor) const;

  mutable volume::Image workLeft_, workRight_, workComposed_;
  mutable std::vector<volume::Image> composedCache_;
  mutable OutputMode composedCacheMode_ = OutputMode::kMonoLeft;
};

// The second gantry angle of a pair from thetaLeftDeg (towards larger angles) whose largest
// parallax over the volume's box meets the budget (xray/stereo_plan, seed 004 §5.3.2). When the
// gantry cannot reach it, met is false and the plan holds the reachable angle with the most
// parallax, and why.
[[nodiscard]] Result<xray::StereoPlan> planPairForVolume(const volume::Volume& volume,
                                                         const xray::ScannerGeometry& g,
                                                         const xray::DrrOptions& drr,
                                                         double thetaLeftDeg,
                                                         const xray::ParallaxBudget& budget);

// The angle offsets of a rocking sequence: n frames over [−amplitude, amplitude] (n = 1: 0).
[[nodiscard]] std::vector<double> rockingOffsets(double amplitudeDeg, int frames);

// Where sprites were drawn into a grey eye: the coverage-weighted centre (pixel i spans
// [i, i+1)) of what differs between `drawn` and the same eye without sprites; exact for sprite
// colours whose red and blue bracket the grey (the cursor's and the markers'). nullopt: none.
[[nodiscard]] std::optional<glm::dvec2> spriteCentre(const volume::Image& drawn,
                                                     const volume::Image& plain);

// Tints, in an RGB image, the pixels whose centres lie in the ellipse at `centre` with
// half-axes `radiiPx`: colour × (0.4 + 0.6 × the pixel's grey), so the shadow keeps its shading.
void tintEllipse(volume::Image& image, const glm::dvec2& centre, const glm::dvec2& radiiPx,
                 const glm::vec3& colour);

// Draws a ring with a cross at continuous pixel position (u, v) (pixel i spans [i, i+1)),
// antialiased, into an RGB image.
void drawXrayCursor(volume::Image& image, const glm::dvec2& pixel, double radiusPx,
                    const glm::vec3& colour);

}  // namespace dc::viewer
