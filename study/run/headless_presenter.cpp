#include "study/run/headless_presenter.h"

#include <thread>

namespace dc::study {

HeadlessPresenter::HeadlessPresenter(Observer& observer, const HeadlessOptions& options)
    : observer_(observer),
      options_(options),
      rng_(options.seed),
      now_(std::chrono::steady_clock::now()) {}

Result<void> HeadlessPresenter::beginTrial(const TrialStimulus& stimulus) {
  if (options_.realDelayMsPerTrial > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(options_.realDelayMsPerTrial));
  }
  firstShown_ = false;
  return observer_.beginTrial(stimulus.trial, stimulus.cursorStart);
}

Result<std::chrono::steady_clock::time_point> HeadlessPresenter::presentFrame(
    const std::array<double, 3>&) {
  using namespace std::chrono;
  const auto interval =
      duration_cast<steady_clock::duration>(duration<double>(1.0 / options_.refreshHz));
  if (!firstShown_) {
    // The virtual clock never runs behind the real one.
    now_ = std::max(now_ + interval, steady_clock::now());
    first_ = now_;
    firstShown_ = true;
  } else {
    int intervals = 1;
    if (options_.stallProbability > 0 &&
        static_cast<double>(rng_() >> 11) * 0x1.0p-53 < options_.stallProbability) {
      intervals += 1 + static_cast<int>(rng_() % 3);
    }
    now_ += intervals * interval;
  }
  ++frames_;
  return now_;
}

std::vector<CursorAction> HeadlessPresenter::pollInput() {
  const double elapsed = std::chrono::duration<double>(now_ - first_).count();
  return observer_.actionsUntil(elapsed);
}

std::string HeadlessPresenter::collectFeedback(const std::string&) {
  return options_.feedback.empty() ? observer_.feedback() : options_.feedback;
}

}  // namespace dc::study
