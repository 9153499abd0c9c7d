// What shows a trial's stimulus and reads the participant's cursor: the viewer implements it
// with real rendering; HeadlessPresenter (headless_presenter.h) drives an Observer without
// drawing. The trial runner only talks to this interface.
#pragma once

#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "study/data/observer.h"
#include "study/data/protocol.h"
#include "study/data/session_plan.h"
#include "volume/base/result.h"

namespace dc::study {

struct TrialStimulus {
  const Protocol& protocol;
  const SystemSpec& system;    // the settings of the system being tested
  const DatasetSpec& dataset;  // what to show
  const PlannedTrial& trial;   // cue condition, target (drawn only to highlight it), practice
  std::array<double, 3> cursorStart{};
  int number = 0;  // 1-based, of `count` in the session
  int count = 0;
};

// A run of consecutive trials of one system and cue (the participant is told before it starts).
struct BlockInfo {
  int number = 0;  // 1-based, of `count` in the session
  int count = 0;
  StudySystem system = StudySystem::kXray;
  Cue cue = Cue::kStereo;
  bool first = false;  // the first block shown in this run (instructions come with it)
};

class StimulusPresenter {
 public:
  virtual ~StimulusPresenter() = default;
  // "human" when a person answers through it, "scripted" for replay files and simulations.
  [[nodiscard]] virtual std::string source() const = 0;
  // Stored with the session: "viewer", "script:FILE", "simulated:seed=N".
  [[nodiscard]] virtual std::string observer() const = 0;
  [[nodiscard]] virtual double refreshHz() const = 0;

  // Prepares the scene for one trial (nothing is shown yet).
  [[nodiscard]] virtual Result<void> beginTrial(const TrialStimulus& stimulus) = 0;
  // Shows one frame with the 3D cursor at `cursorUnit` and returns the steady-clock time at
  // which it became visible (the buffer swap).
  [[nodiscard]] virtual Result<std::chrono::steady_clock::time_point> presentFrame(
      const std::array<double, 3>& cursorUnit) = 0;
  // Cursor actions since the last poll.
  [[nodiscard]] virtual std::vector<CursorAction> pollInput() = 0;
  virtual void endTrial() = 0;

  // The end-of-session comments (a person types them; scripts carry theirs).
  [[nodiscard]] virtual std::string collectFeedback(const std::string& prompt) = 0;

  // Makes what the trials will show before the first of them (the viewer: every condition's
  // scene, with progress on screen); presenters that draw nothing make nothing.
  [[nodiscard]] virtual Result<void> prepareSession(const std::vector<TrialStimulus>&) {
    return {};
  }
  // Before a block's first trial: a screen naming the block, until the participant is ready.
  [[nodiscard]] virtual Result<void> startBlock(const BlockInfo&) { return {}; }
  // After a practice trial: the true target shown, until the participant goes on.
  [[nodiscard]] virtual Result<void> showPracticeTarget(const TrialStimulus&,
                                                        const std::array<double, 3>&) {
    return {};
  }
  // Whether the session should end now (Esc confirmed in the window).
  [[nodiscard]] virtual bool endRequested() const { return false; }
  // How long the last beginTrial kept the participant waiting for the stimulus (a screen's
  // prompt not counted); none where no person waits (headless, simulated).
  [[nodiscard]] virtual std::optional<double> lastStimulusWaitS() const { return std::nullopt; }
  // The virtual eye separation (mm) of the last trial's stereo images; none where no stereo
  // image was made (X-ray pairs, motion-only cues, presenters that draw nothing).
  [[nodiscard]] virtual std::optional<double> lastEyeSeparationMm() const { return std::nullopt; }
  // The volume renderer the last trial was drawn with ("raycast" | "stack"); none where
  // nothing is drawn (headless, simulated).
  [[nodiscard]] virtual std::optional<std::string> lastRenderer() const { return std::nullopt; }
};

}  // namespace dc::study
