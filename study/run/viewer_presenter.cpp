// The interactive presenter on the stereo viewer (viewer/trial_view.h): a GLFW window showing
// the trial's volume (or its X-ray pair / sequence) with the condition's cues, the 3D cursor drawn
// into both eyes at its depth, and the participant's mouse, wheel and keys as cursor actions.
#include "study/run/viewer_presenter.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "study/run/session_stop.h"
#include "study/run/trial_view_params.h"
#include "viewer/gl/glfw_window_context.h"
#include "viewer/trial_view.h"
#include "volume/base/format.h"

namespace dc::study {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

class ViewerPresenter final : public StimulusPresenter {
 public:
  ViewerPresenter(const Protocol& p, const std::string& screenshotDir) : protocol_(p) {
    view_.setStopCheck([] { return stopRequested(); });
    view_.setScreenshotDir(screenshotDir);
  }

  std::string source() const override { return "human"; }
  std::string observer() const override { return "viewer"; }
  double refreshHz() const override { return protocol_.display.refreshHz; }

  Result<void> beginTrial(const TrialStimulus& st) override {
    if (auto ok = openWindow(); !ok) return ok;
    view_.setLabel(
        strf("trial %d of %d%s", st.number, st.count, st.trial.isPractice ? " (practice)" : ""));
    const auto t0 = std::chrono::steady_clock::now();
    const TrialViewParams p = paramsFor(st);
    auto ok = view_.begin(p);
    lastBeginS_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    longestBeginS_ = std::max(longestBeginS_, lastBeginS_);
    if (!ok) return ok;
    current_ = &st;
    currentParams_ = p;
    // The reference cue: where the target is, before its trial's clock starts (which is at the
    // stimulus's first frame: the Enter that leaves this screen is not an answer).
    if (view_.hasReference()) return showReference(st, p, true);
    return ok;
  }

  Result<void> prepareSession(const std::vector<TrialStimulus>& trials) override {
    if (auto ok = openWindow(); !ok) return ok;
    std::vector<TrialViewParams> all;
    for (const TrialStimulus& st : trials) all.push_back(paramsFor(st));
    return view_.prepare(all);
  }

  Result<void> startBlock(const BlockInfo& b) override {
    if (auto ok = openWindow(); !ok) return ok;
    ScreenText t;
    t.heading =
        strf("Block %d of %d: %s, %s", b.number, b.count, systemName(b.system), cueName(b.cue));
    if (b.first) {
      t.lines.push_back(
          "In each trial, place the 3D cursor on the target and confirm. Move the cursor with "
          "the mouse; move it in depth with the wheel or the Up and Down keys; confirm with "
          "Enter or a click.");
      t.lines.push_back("Esc ends the session (you will be asked to confirm).");
    }
    t.lines.push_back("Press Enter when ready.");
    return waitForEnter(
        t, strf("DepthCue study: block %d of %d, press Enter when ready", b.number, b.count));
  }

  Result<void> showPracticeTarget(const TrialStimulus& st,
                                  const std::array<double, 3>& placed) override {
    view_.setTitle("DepthCue study: practice, the target is shown; press Enter");
    for (;;) {
      auto k = view_.showTarget(
          st.trial.targetUnit, placed,
          "Practice: the cursor shows the true target, the blue dot your mark. Press Enter.");
      if (!k) return std::unexpected(k.error());
      if (*k != ScreenKey::kEscape) return {};
      if (confirmEnd()) return {};
    }
  }

  bool endRequested() const override { return ended_; }
  std::optional<double> lastStimulusWaitS() const override { return lastBeginS_; }
  std::optional<double> lastEyeSeparationMm() const override { return view_.eyeSeparationMm(); }
  std::optional<std::string> lastRenderer() const override { return view_.renderer(); }

  Result<std::chrono::steady_clock::time_point> presentFrame(
      const std::array<double, 3>& cursorUnit) override {
    return view_.present(cursorUnit);
  }

  static TrialViewParams paramsFor(const TrialStimulus& st) { return trialViewParams(st); }

  std::vector<CursorAction> pollInput() override {
    std::vector<CursorAction> out;
    for (const TrialViewAction& a : view_.poll()) {
      if (a.escape) {
        // The trial's clock keeps running while the question is up; its frames resume after.
        if (confirmEnd()) return {};
        continue;
      }
      if (a.reference && current_) {
        // Looking again is part of the trial: its clock keeps running.
        (void)showReference(*current_, currentParams_, false);
        continue;
      }
      out.push_back(
          {a.confirm ? CursorAction::Kind::kConfirm : CursorAction::Kind::kMoveTo, a.unit, a.atS});
    }
    return out;
  }

  void endTrial() override {}

  // Typed into a text box in the window; Enter finishes (an empty box saves no comment).
  std::string collectFeedback(const std::string& prompt) override {
    std::fprintf(stderr, "[study] longest wait for a trial's stimulus after its turn: %.0f ms\n",
                 longestBeginS_ * 1000.0);
    if (!openWindow()) return {};
    view_.setTitle("DepthCue study: comments, press Enter to finish");
    ScreenText t;
    t.heading = "The session is complete. Thank you!";
    t.lines = {prompt, "Type your comments, then press Enter."};
    std::string typed;
    auto k = view_.showScreen(t, true, &typed);
    if (!k) std::fprintf(stderr, "[study] comments: %s\n", k.error().message.c_str());
    return typed;
  }

 private:
  Result<void> openWindow() {
    if (opened_) return {};
    const auto& d = protocol_.display;
    TrialWindowOptions w;
    w.monitor = d.monitor;
    w.fullscreen = !d.windowPx;
    w.sizePx = d.windowPx;
    w.profileWidthMm = d.screenWidthMm;
    w.profileWidthPx = d.resolutionPx[0];
    w.title = "DepthCue study: " + protocol_.name;
    if (auto ok = view_.open(w); !ok) return ok;
    opened_ = true;
    return {};
  }

  // Until Enter; Esc there asks whether to end the session.
  Result<void> waitForEnter(const ScreenText& t, const std::string& title) {
    for (;;) {
      view_.setTitle(title);
      auto k = view_.showScreen(t, true);
      if (!k) return std::unexpected(k.error());
      if (*k == ScreenKey::kEnter || *k == ScreenKey::kStopped) return {};
      if (*k == ScreenKey::kEscape && confirmEnd()) return {};
    }
  }

  // The trial's reference view: the target ringed, the instruction beside it, until Enter (Esc
  // asks to end the session).
  Result<void> showReference(const TrialStimulus& st, const TrialViewParams& p, bool before) {
    current_ = &st;
    currentParams_ = p;
    ScreenText t;
    t.heading = strf("Trial %d of %d%s: find %s", st.number, st.count,
                     st.trial.isPractice ? " (practice)" : "", p.instruction.c_str());
    t.lines = {
        "The green ring shows where the target is. It does not show its depth: judge "
        "that in the trial's picture, then place the cursor on the target.",
        before ? "Press Enter to start the trial. In the trial, R shows this picture again."
               : "Press Enter to go back to the trial (its clock has kept running)."};
    for (;;) {
      view_.setTitle(
          strf("DepthCue study: trial %d of %d, the target; press Enter", st.number, st.count));
      auto k = view_.showReference(t);
      if (!k) return std::unexpected(k.error());
      if (*k == ScreenKey::kEnter || *k == ScreenKey::kStopped) break;
      if (*k == ScreenKey::kEscape && confirmEnd()) break;
    }
    view_.setTitle(p.title);
    return {};
  }

  // "Press Esc again to end the session": true (and the session ends) on a second Esc.
  bool confirmEnd() {
    ScreenText t;
    t.heading = "End the session?";
    t.lines = {"Press Esc again to end the session, any other key to continue.",
               "Every trial completed so far is kept; the session can be resumed later."};
    view_.setTitle("DepthCue study: end the session? Esc again ends it");
    auto k = view_.showScreen(t, true);
    ended_ = !k || *k == ScreenKey::kEscape || *k == ScreenKey::kStopped;
    if (ended_) requestStop();
    return ended_;
  }

  static const char* systemName(StudySystem s) {
    return s == StudySystem::kXray ? "stereo X-ray" : "volume rendering";
  }
  static const char* cueName(Cue c) {
    switch (c) {
      case Cue::kStereo:
        return "stereo";
      case Cue::kMotion:
        return "motion";
      case Cue::kStereoMotion:
        break;
    }
    return "stereo + motion";
  }

  const TrialStimulus* current_ = nullptr;  // the trial begun last (its reference view)
  TrialViewParams currentParams_;
  bool opened_ = false;
  bool ended_ = false;
  double lastBeginS_ = 0;     // the last TrialView::begin
  double longestBeginS_ = 0;  // the longest TrialView::begin (switching scenes)
  const Protocol& protocol_;
  TrialView view_;
};

}  // namespace

Result<void> checkStereoOutput(const Protocol& protocol) {
  if (protocol.display.stereoOutput != StereoOutput::kQuadBuffer) return {};
  auto ok = checkQuadBufferStereo("anaglyph, side_by_side or interlaced");
  if (!ok) {
    return badInput(protocol.file, "display.stereo_output \"quad_buffer\" is not available here: " +
                                       ok.error().message);
  }
  return {};
}

Result<std::unique_ptr<StimulusPresenter>> makeViewerPresenter(const Protocol& protocol,
                                                               const std::string& screenshotDir) {
  // Before any session is recorded: no display means no session, not an empty one to resume.
  if (auto ok = checkWindowSystem(); !ok) return std::unexpected(ok.error());
  if (auto ok = checkStereoOutput(protocol); !ok) return std::unexpected(ok.error());
  return std::make_unique<ViewerPresenter>(protocol, screenshotDir);
}

}  // namespace dc::study
