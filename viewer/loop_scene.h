// A scene as the interactive loops see it (`depthcue view` and the study's trial window): its
// frames precomputed and uploaded, the frame on screen at a time, the cursor's patches over it
// (or both eyes for quad-buffer), and cursor input in the scene's own projection: the volume
// scene's stereo rig, or the X-ray scene's LODOX fan rays.
#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/render_context.h"
#include "viewer/stereo_compose.h"
#include "viewer/view_loop.h"
#include "viewer/volume_scene.h"
#include "viewer/xray_scene.h"

namespace dc::viewer {

// A confirmed marker as its scene places it: the world position and, in the X-ray scene, the
// scanner position and the marker's pixel in each radiograph of the frame (when it projects).
struct MarkerReport {
  struct View {
    double thetaDeg = 0.0;
    glm::dvec2 pixel{0.0};
  };
  glm::dvec3 world{0.0};
  std::optional<glm::dvec3> scannerMm;  // X-ray scene only
  std::optional<View> left, right;
};

// The JSON fields of a marker after "marker" (what `depthcue view` prints on a confirm).
[[nodiscard]] std::string markerJson(const MarkerReport& marker);

// What the loop needs of a scene: its cached frames, the frame on screen at a time, the cursor's
// patches over it, and cursor input in that scene's projection.
class LoopScene {
 public:
  virtual ~LoopScene() = default;
  // Precomputes the frames of the current mode and cue and uploads them.
  [[nodiscard]] virtual Result<void> prepare(GlPresenter& presenter) = 0;
  // Uploads the frames prepare() made, again (another scene's frames were on the GPU).
  [[nodiscard]] virtual Result<void> upload(GlPresenter& presenter) { return prepare(presenter); }
  // While the scene is not shown its frames may be kept compactly (8-bit); resume() restores
  // them before the next upload. Bytes held in memory for the frames, either way.
  virtual void suspend() {}
  virtual void resume() {}
  [[nodiscard]] virtual std::size_t frameBytes() const { return 0; }
  [[nodiscard]] virtual int frameAt(double tS) const = 0;
  [[nodiscard]] virtual OutputMode mode() const = 0;       // as asked
  [[nodiscard]] virtual OutputMode shownMode() const = 0;  // motion-only: one eye
  [[nodiscard]] virtual Cue cue() const = 0;
  // The virtual eye separation (mm) the stereo eyes are made with, one value for every frame;
  // none where the scene makes no stereo pair (motion-only, X-ray images shown as they are).
  [[nodiscard]] virtual std::optional<double> eyeSeparationMm() const { return std::nullopt; }
  [[nodiscard]] virtual glm::ivec2 eyeSize() const = 0;
  virtual void setMode(OutputMode m) = 0;
  [[nodiscard]] virtual Result<void> setCue(Cue c) = 0;
  [[nodiscard]] virtual Result<void> pointAt(int frame, const EyePixel& hit, Cursor3D& c) = 0;
  [[nodiscard]] virtual Result<void> moveDepth(int frame, double mm, Cursor3D& c) = 0;
  [[nodiscard]] virtual Result<void> patches(int frame, const Cursor3D& c,
                                             std::vector<ImagePatch>& out) = 0;
  // Quad-buffer: both eyes with the cursor drawn in.
  [[nodiscard]] virtual Result<void> eyes(int frame, const Cursor3D& c, volume::Image& l,
                                          volume::Image& r) = 0;
  [[nodiscard]] virtual MarkerReport marker(int frame, const glm::dvec3& world) const = 0;
  // The keys and wheel that place a followed region or probe (viewer/focus_keys.h): true when
  // the scene used the event (else the loop's own bindings apply).
  virtual bool focusKey(Key /*key*/, KeyMods /*mods*/, const Cursor3D& /*cursor*/) { return false; }
  virtual bool focusScroll(double /*dy*/) { return false; }
  // Turns the scene by azimuth/elevation degrees (the Left/Right keys); true where its frames
  // must be made again (precomputed ones), false where it draws live or cannot turn (X-ray).
  virtual bool turn(double /*azimuthDeg*/, double /*elevationDeg*/) { return false; }
  [[nodiscard]] virtual bool canTurn() const { return false; }
  // Live updates: waits (up to timeoutS) until what the scene shows is exact for the cursor.
  [[nodiscard]] virtual Result<void> settle(double /*timeoutS*/) { return {}; }
  // Waits (at most timeoutS) until frame `frame` has the live focus at the cursor to show: a
  // trial's first stimulus frame shows the region and cursor the participant then moves.
  [[nodiscard]] virtual Result<void> awaitFocus(int /*frame*/, const Cursor3D& /*cursor*/,
                                                double /*timeoutS*/) {
    return {};
  }
  // The keys beyond the loop's own, for the window title ("" when none).
  [[nodiscard]] virtual std::string focusHelp() const { return ""; }
};

// The volume scene (which must outlive the result) and the X-ray scene; status lines go to log.
[[nodiscard]] std::unique_ptr<LoopScene> makeVolumeLoopScene(VolumeScene& scene, std::FILE* log);
// `remake` builds the X-ray scene of another cue (the C key); without it setCue does nothing.
[[nodiscard]] std::unique_ptr<LoopScene> makeXrayLoopScene(std::unique_ptr<XrayScene> scene,
                                                           XraySceneMaker remake, std::FILE* log);

// Moves the cursor under a window position (pixels, top-left origin) through the image the
// presenter last drew. Outside the image nothing moves.
[[nodiscard]] Result<void> pointCursorAt(LoopScene& scene, const GlPresenter& presenter, int frame,
                                         const glm::dvec2& window, Cursor3D& cursor);

// Draws frame `frame` with the cursor into the current context: both eyes into their own back
// buffers for quad-buffer (when the context has them), else the cached frame with the cursor's
// patches uploaded over it. `left`, `right`, `patches` are reused work buffers.
struct FrameScratch {
  volume::Image left, right;
  std::vector<ImagePatch> patches;
};
[[nodiscard]] Result<void> drawFrame(LoopScene& scene, GlPresenter& presenter, RenderContext& ctx,
                                     int frame, const Cursor3D& cursor, FrameScratch& scratch);

}  // namespace dc::viewer
