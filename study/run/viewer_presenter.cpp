// The interactive presenter on the stereo viewer (viewer/trial_view.h): a GLFW window showing
// the trial's volume (or its X-ray pair / sequence) with the condition's cues, the 3D cursor drawn
// into both eyes at its depth, and the participant's mouse, wheel and keys as cursor actions.
#include "study/run/viewer_presenter.h"

#include <iostream>
#include <string>

#include "study/run/trial_view_params.h"
#include "viewer/glfw_window_context.h"
#include "viewer/trial_view.h"
#include "volume/base/format.h"

namespace dc::study {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

class ViewerPresenter final : public StimulusPresenter {
 public:
  explicit ViewerPresenter(const Protocol& p) : protocol_(p) {}

  std::string source() const override { return "human"; }
  std::string observer() const override { return "viewer"; }
  double refreshHz() const override { return protocol_.display.refreshHz; }

  Result<void> beginTrial(const TrialStimulus& st) override {
    TrialViewParams p = trialViewParams(st);
    return view_.begin(p);
  }

  Result<std::chrono::steady_clock::time_point> presentFrame(
      const std::array<double, 3>& cursorUnit) override {
    return view_.present(cursorUnit);
  }

  std::vector<CursorAction> pollInput() override {
    std::vector<CursorAction> out;
    for (const TrialViewAction& a : view_.poll()) {
      out.push_back(
          {a.confirm ? CursorAction::Kind::kConfirm : CursorAction::Kind::kMoveTo, a.unit, a.atS});
    }
    return out;
  }

  void endTrial() override {}

  std::string collectFeedback(const std::string& prompt) override {
    std::cout << prompt << "\n" << std::flush;
    std::string line;
    std::getline(std::cin, line);
    return line;
  }

 private:
  const Protocol& protocol_;
  TrialView view_;
};

}  // namespace

Result<std::unique_ptr<StimulusPresenter>> makeViewerPresenter(const Protocol& protocol) {
  // Before any session is recorded: no display means no session, not an empty one to resume.
  if (auto ok = checkWindowSystem(); !ok) return std::unexpected(ok.error());
  return std::make_unique<ViewerPresenter>(protocol);
}

}  // namespace dc::study
