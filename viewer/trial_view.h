// One study trial in the viewer's window: the trial's settings in the viewer's own types
// (study/run maps a protocol's onto them; nothing here reads the protocol's words), the cursor
// in unit-cube coordinates of the data set.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/display_profile.h"
#include "viewer/motion_cue.h"
#include "viewer/output_mode.h"
#include "viewer/renderer_choice.h"
#include "viewer/screen_text.h"
#include "viewer/stereo_camera.h"
#include "volume/base/conditions.h"
#include "volume/base/result.h"
#include "volume/focus_context.h"
#include "volume/patient_frame.h"
#include "volume/render_settings.h"

namespace dc::viewer {

// The X-ray system: the pair's scan-angle difference, the gantry sweep and frames of the motion
// cue (radiographs synthesised from the data set).
struct XrayTrialParams {
  double stereoAngleDeg = 0;
  bool stereoAngleAuto = false;  // plan the pair for the parallax budget instead
  double motionRangeDeg = 0;
  int motionFrames = 0;
  std::optional<std::array<double, 2>> window;  // radiograph display window; auto if absent
  std::string attenuation = "auto";             // xray/drr.h parseAttenuation's form

  bool operator==(const XrayTrialParams&) const = default;
};

// Every member is set by the caller: the defaults of a study are the protocol's.
struct TrialViewParams {
  std::string source;  // data set: file or phantom:head[:N]
  // The data set's second volume where the technique (dual, visibility) reads it; else empty.
  std::string secondSource;
  // The data set's voxel size in mm where it overrides the file's.
  std::optional<std::array<double, 3>> spacingMm;
  std::string orientation;  // the data set's voxel axes ("LPI"); empty: the file's
  // The volume system's anatomical view (volume/patient_frame.h); none: the volume's own axes.
  std::optional<volume::AnatomicalView> view;
  StudySystem system = StudySystem::kVolume;
  Cue cue = Cue::kStereo;
  DisplayProfile display;  // the screen, its pixels and the viewing distance
  double budgetDeg = 0;    // parallax budget β (seed 004 §4.2)
  OutputMode mode = OutputMode::kAnaglyphDubois;
  CameraModel camera = CameraModel::kOffAxis;
  int imageSize = 0;              // pixels per eye side; the X-ray detector is fitted to it
  MotionParams motion;            // the volume's rocking; its period is the X-ray sweep's too
  volume::RenderSettings render;  // the volume system's
  // The volume system's focus+context technique (seed 000 region enhancement).
  volume::TechniqueParams technique;
  std::string transferFunction;  // a preset name (TransferFunction::presetNames) or a JSON file
  // The volume system's renderer: the texture stack live or the ray caster's precomputed frames.
  VolumeRenderer renderer = VolumeRenderer::kAuto;
  XrayTrialParams xray;
  std::string title;  // the window's, set once the trial is ready
  // The target cue (issue 12): the feature's instruction shown to the participant, and with
  // "highlight" the target itself drawn distinct (both eyes, every motion frame).
  std::string instruction;                             // "the red bead"
  std::optional<std::array<double, 3>> highlightUnit;  // the target's centre (unit cube)
  double highlightRadiusUnit = 0;                      // its radius (unit cube)
  // With the "reference" cue: the target shown ringed in a mono reference view before the
  // trial and on request (R) during it; the stimulus itself is unchanged.
  std::optional<std::array<double, 3>> referenceUnit;  // the target's centre (unit cube)
  double referenceRadiusUnit = 0;                      // its radius (unit cube); 0: a point

  bool operator==(const TrialViewParams&) const = default;
};

struct TrialViewAction {
  bool confirm = false;  // else: the cursor moved to `unit`
  std::array<double, 3> unit{};
  double atS = 0;          // seconds after the trial's first frame
  bool escape = false;     // Esc: the participant or researcher wants to end the session
  bool reference = false;  // R: the participant asks to see the reference view again
};

// The session's window: full screen on a monitor, or a fixed size (else each trial's size),
// and the display profile the stimuli are made for, so that an image pixel covers the
// profile's pixel pitch on this monitor (the parallax budget in mm holds).
struct TrialWindowOptions {
  int monitor = 0;
  bool fullscreen = false;
  std::optional<std::array<int, 2>> sizePx;
  double profileWidthMm = 520;
  int profileWidthPx = 1920;
  std::string title = "DepthCue study";
};

enum class ScreenKey { kEnter, kEscape, kOther, kStopped };

class TrialView {
 public:
  TrialView();
  ~TrialView();
  // Loads (and caches) the data set, builds the condition's scene, opens the window once. A
  // trial whose parameters equal the last one's (title and instruction aside: consecutive
  // trials of one condition, unless each highlights its own target) keeps its scene: the
  // radiographs and precomputed frames are not made again.
  [[nodiscard]] Result<void> begin(const TrialViewParams& p);
  // Presents one frame with the cursor; returns when the buffers were swapped.
  [[nodiscard]] Result<std::chrono::steady_clock::time_point> present(
      const std::array<double, 3>& cursorUnit);
  // Mouse (x/y through the layout), wheel and Up/Down (depth), Enter/click (confirm).
  [[nodiscard]] std::vector<TrialViewAction> poll();

  // Opens the session's window before anything is prepared (without it, begin opens one).
  [[nodiscard]] Result<void> open(const TrialWindowOptions& o);
  // Makes the scenes of all the given trials now, one per distinct condition, with progress
  // and an estimate on screen and on stderr; begin() then only switches between them. Scenes
  // not on screen keep their frames as 8-bit RGBA.
  [[nodiscard]] Result<void> prepare(const std::vector<TrialViewParams>& trials);
  // A text screen. wait = false: drawn once. Else until a key: with `typed`, a text box whose
  // Enter ends it (the text in *typed), else Enter, Esc or any other key; kStopped once the
  // stop check says so. Input that arrived before the screen was drawn is dropped.
  [[nodiscard]] Result<ScreenKey> showScreen(const ScreenText& s, bool wait,
                                             std::string* typed = nullptr);
  // The current trial's stimulus with the cursor at `targetUnit` and a marker at `placedUnit`,
  // `text` beside it, until Enter (or the stop check).
  [[nodiscard]] Result<ScreenKey> showTarget(const std::array<double, 3>& targetUnit,
                                             const std::array<double, 3>& placedUnit,
                                             const std::string& text);
  // The current trial's reference view (its referenceUnit ringed; made in prepare, else now)
  // on a screen with `text`, until Enter, Esc or the stop check. Nothing to show (the trial
  // has no reference target): kEnter at once.
  [[nodiscard]] Result<ScreenKey> showReference(const ScreenText& text);
  // Whether the current trial has a reference view.
  [[nodiscard]] bool hasReference() const;
  // The current trial's virtual eye separation (LoopScene::eyeSeparationMm); none before a
  // trial has begun.
  [[nodiscard]] std::optional<double> eyeSeparationMm() const;
  // The current trial's volume renderer ("raycast" or "stack"; "" for the X-ray system).
  [[nodiscard]] std::string renderer() const;
  // Drawn beside the stimulus in every frame of the trials that follow ("trial 3 of 12").
  void setLabel(const std::string& text);
  void setTitle(const std::string& title);
  // Saves the first frame of each kind of screen (preparing, a block, a practice target, the
  // comments box, the first frames of trials 1 and 2) as DIR/KIND.png: documentation and tests.
  void setScreenshotDir(const std::string& dir);
  // Polled while waiting on screens: true ends the wait (a signal asked to stop).
  void setStopCheck(std::function<bool()> stop);

 private:
  struct Impl;

  std::unique_ptr<Impl> impl_;
};

}  // namespace dc::viewer
