// One study trial in the viewer's window, behind a header free of rendering types (so that
// study/run can include it beside study/data, whose DepthCue differs from volume's): the
// protocol's settings in plain words, the cursor in unit-cube coordinates of the data set.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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
  // The target cue (issue 12): the feature's instruction shown to the participant, and with
  // "highlight" the target itself drawn distinct (both eyes, every motion frame).
  std::string instruction;                             // "the red bead"
  std::string targetCue = "text";                      // highlight | text
  std::optional<std::array<double, 3>> highlightUnit;  // the target's centre (unit cube)
  double highlightRadiusUnit = 0;                      // its radius (unit cube)

  bool operator==(const TrialViewParams&) const = default;
};

struct TrialViewAction {
  bool confirm = false;  // else: the cursor moved to `unit`
  std::array<double, 3> unit{};
  double atS = 0;  // seconds after the trial's first frame
};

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

 private:
  struct Impl;

  std::unique_ptr<Impl> impl_;
};

}  // namespace dc::viewer
