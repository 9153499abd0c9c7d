// The stereo volume scene without GL: a volume placed on a physical display, rendered per eye
// by the ray caster for a rig at a rocking angle, with the 3D cursor and markers composited
// in and the eyes composed for an output mode. A RenderContext presents what it makes.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "viewer/cursor.h"
#include "viewer/display_profile.h"
#include "viewer/eye_renderer.h"
#include "viewer/focus_keys.h"
#include "viewer/followed_region.h"
#include "viewer/gl/image_patch.h"
#include "viewer/live_region.h"
#include "viewer/motion_cue.h"
#include "viewer/stereo_camera.h"
#include "viewer/stereo_pair.h"
#include "viewer/two_volume_technique.h"
#include "volume/focus_context.h"
#include "volume/raycaster.h"
#include "volume/render_settings.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::viewer {

struct VolumeSceneParams {
  DisplayProfile display;
  OutputMode mode = OutputMode::kAnaglyphDubois;
  CameraModel model = CameraModel::kOffAxis;
  std::optional<double> eyeSeparationMm;
  double budgetDeg = kDefaultParallaxBudgetDeg;
  int eyeWidthPx = 0, eyeHeightPx = 0;  // 0: from the display and mode
  // Turns the world for an anatomical view (volume/patient_frame.h; identity: none); the
  // azimuth and elevation are offsets from it.
  glm::dmat3 viewFromWorld{1.0};
  double azimuthDeg = 0, elevationDeg = 0;
  double fill = 0.8;  // of the smaller screen side covered by the bounding sphere
  Cue cue = Cue::kStereo;
  MotionParams motion;
  PairStrategy strategy = PairStrategy::kExact;
  volume::RenderSettings render;
  // Region enhancement (seed 000) with the region fixed in the data (the protocol's ROI),
  // seed 001's focal probe, or with `second`: seed 000's dual modality and seed 003's
  // visibility guidance (viewer/two_volume_technique.h).
  volume::TechniqueParams technique;
  SecondVolume second;
  // Region: its centre is the 3D cursor in every eye (FollowedRegion: base components per eye
  // frame within regionBudgetMiB, the footprint redrawn per move), instead of technique.roi's
  // fixed centre. Not with on-axis cameras. regionPartialStorage: n; 0 chooses it.
  bool regionFollowsCursor = false;
  int regionPartialStorage = 0;
  double regionBudgetMiB = kRegionBudgetMiB;
  // The probe likewise (viewer/probe_follower.h): the plain shaded frames precomputed, its
  // screen footprint redrawn per move. Not with on-axis cameras.
  bool probeFollowsCursor = false;
  // Set: a worker thread makes the followed region's updates (viewer/live_region.h) and
  // presenting pastes the newest finished one; unset: presenting updates synchronously.
  std::optional<LiveOptions> live;
  CursorStyle cursorStyle;
  CursorStyle markerStyle{1.5, {0.1f, 0.9f, 1.0f}, 1.0f};
};

// Lays the patches over the composed image.
void applyPatches(const std::vector<ImagePatch>& patches, volume::Image& composed);

// One presented moment: the eyes a condition needs (motion-only: `left` holds the centre eye).
struct SceneFrame {
  double spinDeg = 0;
  volume::Image left, right;
  // The eyes composed without cursor for composedMode (precompute fills it), so presenting
  // recomposes only the cursor's window.
  volume::Image composed;
  std::optional<OutputMode> composedMode;
  int slot = -1;  // a followed region's slot of the frame's first eye (the right eye: slot + 1)
};

class VolumeScene {
 public:
  // The volume must outlive the scene.
  [[nodiscard]] static Result<std::unique_ptr<VolumeScene>> create(const volume::Volume& volume,
                                                                   volume::TransferFunction tf,
                                                                   const VolumeSceneParams& p);

  [[nodiscard]] Result<StereoRig> rigAt(double spinDeg) const;
  [[nodiscard]] Result<SceneFrame> renderFrame(double spinDeg) const;
  // Stereo-only: the one frame; motion cues: one period of frames (sequenceAngles). With
  // eachFrame set, it is called on every frame as soon as it is made (a repeated angle's copy
  // too) and may take its images (PackedFrames::add), so that only one frame's float images
  // are held at a time; the frames returned then keep what it left.
  [[nodiscard]] Result<std::vector<SceneFrame>> precompute(
      double* milliseconds = nullptr, const std::function<void(SceneFrame&)>& eachFrame = {}) const;
  // Draws the cursor (may be null) and its markers into the frame's eyes and composes them:
  // the frame's cached composition is copied and only the sprites' window is recomposed.
  // cursorRays (optional) counts the rays cast for the cursor: the volume is not re-rendered.
  // Not thread-safe (it reuses work buffers).
  [[nodiscard]] Result<void> present(const SceneFrame& frame, const Cursor3D* cursor,
                                     volume::Image& out, std::int64_t* cursorRays = nullptr) const;
  // The cursor and markers as patches over frame.composed (which must be filled): what a
  // presenter with the frame cached draws on top of it each display frame.
  [[nodiscard]] Result<void> presentPatches(const SceneFrame& frame, const Cursor3D& cursor,
                                            std::vector<ImagePatch>& patches,
                                            std::int64_t* cursorRays = nullptr) const;
  // The eyes with the cursor and markers drawn in, not composed (quad-buffer output).
  [[nodiscard]] Result<void> presentEyes(const SceneFrame& frame, const Cursor3D& cursor,
                                         volume::Image& left, volume::Image& right,
                                         std::int64_t* cursorRays = nullptr) const;

  [[nodiscard]] const VolumeSceneParams& params() const { return p_; }
  void setMode(OutputMode m) { p_.mode = m; }
  // Changing the cue changes the angles the eye separation must suit (fixEyeSeparation).
  void setCue(Cue c);
  // Turns the view: azimuth and elevation offsets in degrees (elevation kept within ±85°);
  // the eye separation is fitted again, as for a new cue.
  void turn(double azimuthDeg, double elevationDeg);
  // The virtual eye separation of every frame's stereo rig: given, or the budget's (eq. 21) at
  // the least favourable angle of the motion sequence, so the eyes keep one separation while
  // the volume rocks; none when the cue shows one eye.
  [[nodiscard]] std::optional<double> eyeSeparationMm() const;
  [[nodiscard]] const EyeViewport& viewport() const { return viewport_; }
  [[nodiscard]] const EyeRenderer& renderer() const { return *renderer_; }
  [[nodiscard]] std::array<glm::dvec3, 2> boundsWorld() const { return volume_.worldBounds(); }
  // The output mode the frames are composed with (motion-only shows the centre eye alone).
  [[nodiscard]] OutputMode effectiveMode() const;
  // The region following the cursor, once precompute has made its slots (else null), and what
  // the scene said about it (how updates are made, or why the region stays fixed).
  [[nodiscard]] const FollowedRegion* followedRegion() const { return follow_.get(); }
  [[nodiscard]] const std::string& regionNote() const { return regionNote_; }
  // The viewer's live mode: the probe follows the cursor too, updates come from a worker.
  void followLive(const LiveOptions& o) {
    p_.probeFollowsCursor = true;
    p_.live = o;
  }
  // The live worker once precompute has made it (else null), and waiting for its exact updates
  // of the newest point (true; false after timeoutS). Without one: true at once.
  [[nodiscard]] LiveRegion* liveRegion() const { return live_.get(); }
  [[nodiscard]] Result<bool> settle(double timeoutS) const;
  // Asks the worker for the focus at the cursor and waits until `frame`'s shown eyes have an
  // update of it (true; false after timeoutS). Without one: true at once.
  [[nodiscard]] Result<bool> awaitShown(const SceneFrame& frame, const Cursor3D& cursor,
                                        double timeoutS) const;
  // Where the followed region or probe is when keys place it (viewer/focus_keys.h); whether
  // there is one, and whether it has a shape the keys turn and scale (the probe).
  [[nodiscard]] bool hasFocus() const { return follows(); }
  [[nodiscard]] bool focusHasShape() const { return probe_ != nullptr; }
  [[nodiscard]] const FocusPlacement& placement() const { return placement_; }
  void setPlacement(const FocusPlacement& p) { placement_ = p; }
  // The point the region or probe is centred on: the cursor's, or the placed one (world).
  [[nodiscard]] glm::dvec3 focusCentre(const Cursor3D& cursor) const;
  // Dual or visibility, when set; techniqueNote() says how it is applied (one line).
  [[nodiscard]] const TwoVolumeTechnique* twoVolume() const { return twoVolume_.get(); }
  [[nodiscard]] const std::string& techniqueNote() const { return techniqueNote_; }

 private:
  VolumeScene(const volume::Volume& v, volume::TransferFunction tf, const VolumeSceneParams& p);
  [[nodiscard]] Result<void> drawCursors(const StereoRig& rig, Eye eye, const Cursor3D& cursor,
                                         volume::Image& image, std::int64_t& rays) const;
  // The union of the sprites' windows in the eyes a frame shows (x0, y0, x1, y1).
  [[nodiscard]] glm::ivec4 spriteRegion(const StereoRig& rig, const Cursor3D& cursor) const;
  [[nodiscard]] Result<void> composeFrame(SceneFrame& f) const;
  // The budget's eye separation as the smallest over the angles the cue shows (stereo: 0;
  // a motion sequence: its angles; interactive rotation: every whole degree).
  [[nodiscard]] Result<void> fixEyeSeparation();
  [[nodiscard]] bool follows() const;
  // Seed 000's classification a followed region uses: region enhancement's, or dual's.
  [[nodiscard]] const volume::FocusContext* regionTechnique() const;
  // The eyes a frame shows, in slot order.
  [[nodiscard]] std::vector<Eye> shownEyes() const;
  [[nodiscard]] Result<SceneFrame> renderFollowedFrame(double spinDeg, int slot) const;
  // The union (x0, y0, x1, y1) of the followed region's footprints in the shown eyes, and
  // the region redrawn at the cursor into those eyes' images over them.
  [[nodiscard]] glm::ivec4 regionFootprint(const StereoRig& rig, const Cursor3D& cursor) const;
  [[nodiscard]] Result<void> updateRegion(const SceneFrame& frame, const StereoRig& rig,
                                          const Cursor3D& cursor, volume::Image& left,
                                          volume::Image& right) const;
  // Live: asks the worker for the region at the cursor and takes the frame's newest updates.
  [[nodiscard]] Result<void> takeLive(const SceneFrame& frame, const Cursor3D& cursor) const;
  // The update takeLive took for a shown eye (null: none yet, or the eye is not shown).
  [[nodiscard]] const LiveUpdate* shownUpdate(Eye eye) const;
  // The cursor layer's technique at the focus (its region centre, or the probe moved there).
  void focusTechniqueAt(const Cursor3D& cursor) const;
  [[nodiscard]] Result<void> makeLive(const std::vector<double>& angles) const;
  const volume::Volume& volume_;
  VolumeSceneParams p_;
  std::optional<double> budgetSeparationMm_;  // fixEyeSeparation's, when none is given
  bool budgetFallback_ = false;               // it came from the 0.028·d rule
  EyeViewport viewport_;
  std::unique_ptr<volume::RayCaster> caster_;
  std::unique_ptr<EyeRenderer> renderer_;
  std::unique_ptr<volume::FocusContext> technique_;  // region enhancement, when set
  mutable glm::dvec3 roiCentre_;                     // the region's centre (unit cube)
  mutable std::unique_ptr<FollowedRegion> follow_;
  mutable std::unique_ptr<LiveRegion> live_;  // after follow_: it goes first
  mutable std::vector<std::shared_ptr<const LiveUpdate>> liveShown_;  // the shown eyes'
  mutable std::string regionNote_;
  FocusPlacement placement_;
  // Seed 001's focal probe, when set; moved with the focus for the cursor layer.
  mutable std::unique_ptr<volume::FocalProbe> probe_;
  std::unique_ptr<TwoVolumeTechnique> twoVolume_;
  std::string techniqueNote_;
  mutable volume::Image workLeft_, workRight_, workComposed_;
};

}  // namespace dc::viewer
