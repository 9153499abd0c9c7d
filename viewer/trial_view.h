// One study trial in the viewer's window, behind a header free of rendering types (so that
// study/run can include it beside study/data, whose DepthCue differs from volume's): the
// protocol's settings in plain words, the cursor in unit-cube coordinates of the data set.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/screen_text.h"
#include "volume/base/result.h"

namespace dc::viewer {

struct TrialViewParams {
  std::string source;             // data set: file or phantom:head[:N]
  std::string system = "volume";  // volume | xray (radiographs synthesised from the data set)
  std::string cue;                // stereo | motion | stereo_motion
  double screenWidthMm = 520, screenHeightMm = 325, viewingDistanceMm = 700;
  int widthPx = 1920, heightPx = 1200;
  double budgetDeg = 1.5;
  std::string stereoOutput = "anaglyph";  // anaglyph | quad_buffer | side_by_side | interlaced
  std::string stereoCamera = "off_axis";
  std::string compositing = "dvr";
  std::string transferFunction = "bone";
  int imageSize = 512;
  double amplitudeDeg = 15, periodS = 4;
  // X-ray: the pair's scan-angle difference, the gantry sweep and frames of the motion cue.
  double xrayStereoAngleDeg = 4, xrayMotionRangeDeg = 20;
  bool xrayStereoAngleAuto = false;  // plan the pair for the parallax budget instead
  int xrayMotionFrames = 24;
  std::optional<std::array<double, 2>> xrayWindow;  // radiograph display window; auto if absent
  std::string title = "DepthCue study";             // the window's, set once the trial is ready

  bool operator==(const TrialViewParams&) const = default;
};

struct TrialViewAction {
  bool confirm = false;  // else: the cursor moved to `unit`
  std::array<double, 3> unit{};
  double atS = 0;       // seconds after the trial's first frame
  bool escape = false;  // Esc: the participant or researcher wants to end the session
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
  // trial whose parameters equal the last one's (title aside: consecutive trials of one
  // condition) keeps its scene: the radiographs and precomputed frames are not made again.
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
