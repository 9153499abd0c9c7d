// A replay file of cursor actions: one block per trial, in session order, for pilots and CI.
//
//   # comment
//   feedback Text of the end-of-session comments
//   trial                      starts the next trial's block (optional before the first)
//   0.50 move 0.40 0.45 0.30   at 0.5 s, cursor to a unit-cube position
//   1.20 nudge 0 0 0.05        by an offset
//   1.80 aim 0.01 0 0          to the trial's target plus an offset (scripted tests)
//   2.00 confirm               place the marker; ends the block
//
// Times are seconds in [0, 86400] from the trial's first frame, not decreasing within a block;
// move positions lie in [0, 1], nudge and aim offsets in [-1, 1]. Errors name file and line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "study/data/observer.h"

namespace dc::study {

struct ScriptAction {
  enum class Kind { kMove, kNudge, kAim, kConfirm };
  Kind kind = Kind::kMove;
  double atS = 0.0;
  std::array<double, 3> value{};
  int line = 0;
};

struct CursorScript {
  std::string file;
  std::vector<std::vector<ScriptAction>> trials;  // each ends with a confirm
  std::string feedback;
};

// Every problem in the file, each with its line.
[[nodiscard]] std::expected<CursorScript, std::vector<Error>> parseCursorScript(
    const std::string& text, const std::string& file);
[[nodiscard]] std::expected<CursorScript, std::vector<Error>> loadCursorScript(
    const std::string& path);

class ScriptedObserver final : public Observer {
 public:
  explicit ScriptedObserver(CursorScript script) : script_(std::move(script)) {}
  [[nodiscard]] std::string describe() const override { return "script:" + script_.file; }
  // Trial i replays block i; a script with too few blocks is an error naming the file.
  [[nodiscard]] Result<void> beginTrial(const PlannedTrial& trial,
                                        const std::array<double, 3>& cursorStart) override;
  [[nodiscard]] std::vector<CursorAction> actionsUntil(double timeS) override {
    return queue_.until(timeS);
  }
  [[nodiscard]] std::string feedback() const override { return script_.feedback; }

 private:
  CursorScript script_;
  ActionQueue queue_;
};

}  // namespace dc::study
