// Who answers a trial when no person does: the one shape of a response (cursor actions stamped
// with the time since the trial's first frame), shared by replay scripts and simulated observers.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "study/data/session_plan.h"
#include "volume/base/result.h"

namespace dc::study {

struct CursorAction {
  enum class Kind {
    kMoveTo,   // cursor to `value` (unit cube)
    kMoveBy,   // cursor by `value`
    kConfirm,  // place the marker where the cursor is
  };
  Kind kind = Kind::kMoveTo;
  std::array<double, 3> value{};
  double atS = 0.0;  // seconds after the trial's first presented frame
};

class Observer {
 public:
  virtual ~Observer() = default;
  // "script:FILE" or "simulated:seed=N": stored with the session.
  [[nodiscard]] virtual std::string describe() const = 0;
  // Prepares the answers for one trial; the cursor starts at `cursorStart`.
  [[nodiscard]] virtual Result<void> beginTrial(const PlannedTrial& trial,
                                                const std::array<double, 3>& cursorStart) = 0;
  // The actions due by `timeS` (seconds since the first frame), each returned once.
  [[nodiscard]] virtual std::vector<CursorAction> actionsUntil(double timeS) = 0;
  // End-of-session comments.
  [[nodiscard]] virtual std::string feedback() const = 0;
};

// Hands out the actions of a time-sorted list as the clock passes them.
class ActionQueue {
 public:
  void reset(std::vector<CursorAction> actions) {
    actions_ = std::move(actions);
    next_ = 0;
  }
  [[nodiscard]] std::vector<CursorAction> until(double timeS) {
    std::vector<CursorAction> out;
    while (next_ < actions_.size() && actions_[next_].atS <= timeS)
      out.push_back(actions_[next_++]);
    return out;
  }

 private:
  std::vector<CursorAction> actions_;
  std::size_t next_ = 0;
};

}  // namespace dc::study
