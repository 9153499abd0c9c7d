// A presenter that draws nothing: a virtual steady clock advances one refresh interval per
// frame (with optional seeded stalls that drop frames), and an Observer supplies the cursor.
// Runs a simulated session in milliseconds while recording realistic times.
#pragma once

#include <cstdint>
#include <random>

#include "study/run/stimulus_presenter.h"

namespace dc::study {

struct HeadlessOptions {
  double refreshHz = 60.0;
  double stallProbability = 0.0;  // chance that a frame takes 2–4 intervals
  std::uint64_t seed = 1;
  int realDelayMsPerTrial = 0;  // real sleep before each trial (crash tests)
  std::string feedback;         // overrides the observer's comments when not empty
};

class HeadlessPresenter final : public StimulusPresenter {
 public:
  HeadlessPresenter(Observer& observer, const HeadlessOptions& options);

  [[nodiscard]] std::string source() const override { return "scripted"; }
  [[nodiscard]] std::string observer() const override { return observer_.describe(); }
  [[nodiscard]] double refreshHz() const override { return options_.refreshHz; }
  [[nodiscard]] Result<void> beginTrial(const TrialStimulus& stimulus) override;
  [[nodiscard]] Result<std::chrono::steady_clock::time_point> presentFrame(
      const std::array<double, 3>& cursorUnit) override;
  [[nodiscard]] std::vector<CursorAction> pollInput() override;
  void endTrial() override {}
  [[nodiscard]] std::string collectFeedback(const std::string& prompt) override;

  [[nodiscard]] std::int64_t framesPresented() const { return frames_; }

 private:
  Observer& observer_;
  HeadlessOptions options_;
  std::mt19937_64 rng_;
  std::chrono::steady_clock::time_point now_;
  std::chrono::steady_clock::time_point first_;
  bool firstShown_ = false;
  std::int64_t frames_ = 0;
};

}  // namespace dc::study
