// A seeded, simulated participant for pilots, demos and CI: the placement error along the
// depth axis and the response time depend on the cue, in the range of seed 004's Table 4.
#pragma once

#include <cstdint>

#include "study/data/observer.h"

namespace dc::study {

// Error and time of one (system, cue) case. Depth is the unit cube's z (the viewing axis of
// both systems' default views); lateral is x and y.
struct CueModel {
  double lateralSd = 0.0;  // unit cube
  double depthSd = 0.0;    // unit cube
  double meanTimeS = 0.0;
};

// Stereo narrows the depth error most, motion less, both together most; the volume system is
// more accurate than X-ray but slower (seed 004 Table 4: distances 0.03–0.10, times 44–87 s).
[[nodiscard]] CueModel simulatedCueModel(StudySystem system, Cue cue);

class SimulatedObserver final : public Observer {
 public:
  // timeScale shrinks response times (a demo can run its trials faster); 1 is realistic.
  explicit SimulatedObserver(std::uint64_t seed, double timeScale = 1.0);
  [[nodiscard]] std::string describe() const override;
  // Trial answers depend only on the seed and the trial index: a resumed session replays the
  // same observer.
  [[nodiscard]] Result<void> beginTrial(const PlannedTrial& trial,
                                        const std::array<double, 3>& cursorStart) override;
  [[nodiscard]] std::vector<CursorAction> actionsUntil(double timeS) override {
    return queue_.until(timeS);
  }
  [[nodiscard]] std::string feedback() const override;

 private:
  std::uint64_t seed_;
  double timeScale_;
  double timeSkill_ = 1.0;   // per-observer factor on time
  double errorSkill_ = 1.0;  // per-observer factor on error
  ActionQueue queue_;
};

}  // namespace dc::study
