#include "study/data/cursor_script.h"

#include <cmath>
#include <sstream>

#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::study {
namespace {

// A block's times run from the trial's first frame; a day is past any trial's limit.
constexpr double kMaxTimeS = 86400;

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::optional<double> number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::expected<CursorScript, std::vector<Error>> parseCursorScript(const std::string& text,
                                                                  const std::string& file) {
  CursorScript s;
  s.file = file;
  std::vector<Error> errors;
  auto fail = [&](int line, const std::string& msg) {
    errors.push_back(Error{ErrorCode::kBadInput, msg, file, line});
  };
  std::vector<ScriptAction> block;
  double lastTime = 0.0;
  std::istringstream in(text);
  int lineNo = 0;
  for (std::string line; std::getline(in, line);) {
    ++lineNo;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const auto w = words(line);
    if (w.empty()) continue;
    if (w[0] == "feedback") {
      const auto at = line.find("feedback") + 8;
      s.feedback = line.size() > at + 1 ? line.substr(at + 1) : "";
      continue;
    }
    if (w[0] == "trial") {
      if (!block.empty()) fail(lineNo, "trial block starts before the previous one confirmed");
      block.clear();
      lastTime = 0.0;
      continue;
    }
    const auto t = number(w[0]);
    if (!t) {
      fail(lineNo,
           "expected a time in seconds ≥ 0, \"trial\" or \"feedback\", not \"" + w[0] + "\"");
      continue;
    }
    if (!(*t >= 0 && *t <= kMaxTimeS)) {
      fail(lineNo, strf("time %g s is outside [0, 86400] s", *t));
      continue;
    }
    if (*t < lastTime) fail(lineNo, strf("time %g s goes back (previous %g s)", *t, lastTime));
    lastTime = std::max(lastTime, *t);
    if (w.size() < 2) {
      fail(lineNo, "missing action after the time (move, nudge, aim, confirm)");
      continue;
    }
    ScriptAction a;
    a.atS = *t;
    a.line = lineNo;
    const std::string& kind = w[1];
    if (kind == "confirm") {
      a.kind = ScriptAction::Kind::kConfirm;
      if (w.size() != 2) fail(lineNo, "confirm takes no values");
      block.push_back(a);
      s.trials.push_back(block);
      block.clear();
      lastTime = 0.0;
      continue;
    }
    if (kind == "move")
      a.kind = ScriptAction::Kind::kMove;
    else if (kind == "nudge")
      a.kind = ScriptAction::Kind::kNudge;
    else if (kind == "aim")
      a.kind = ScriptAction::Kind::kAim;
    else {
      fail(lineNo, "unknown action \"" + kind + "\" (move, nudge, aim, confirm)");
      continue;
    }
    if (w.size() != 5) {
      fail(lineNo, kind + " needs three numbers x y z");
      continue;
    }
    bool good = true;
    for (int i = 0; i < 3; ++i) {
      auto v = number(w[2 + i]);
      if (!v) {
        fail(lineNo, "\"" + w[2 + i] + "\" is not a finite number");
        good = false;
      } else {
        a.value[i] = *v;
      }
    }
    if (good) {
      // Positions lie in the unit cube; offsets past ±1 would leave it from anywhere.
      const bool move = a.kind == ScriptAction::Kind::kMove;
      const double lo = move ? 0.0 : -1.0;
      for (double v : a.value) {
        if (v < lo || v > 1) {
          fail(lineNo, move ? "move positions are unit-cube coordinates in [0, 1]"
                            : kind + " offsets are unit-cube lengths in [-1, 1]");
          good = false;
          break;
        }
      }
    }
    if (good) block.push_back(a);
  }
  if (!block.empty()) fail(block.back().line, "the last trial block has no confirm");
  if (errors.empty() && s.trials.empty()) fail(lineNo, "the script has no trial (no confirm)");
  if (!errors.empty()) return std::unexpected(errors);
  return s;
}

std::expected<CursorScript, std::vector<Error>> loadCursorScript(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return std::unexpected(std::vector<Error>{text.error()});
  return parseCursorScript(*text, path);
}

Result<void> ScriptedObserver::beginTrial(const PlannedTrial& trial, const std::array<double, 3>&) {
  if (trial.index >= static_cast<int>(script_.trials.size())) {
    return badInput(script_.file, strf("the script has %zu trial blocks; trial %d needs one more",
                                       script_.trials.size(), trial.index + 1));
  }
  std::vector<CursorAction> out;
  for (const ScriptAction& a : script_.trials[trial.index]) {
    CursorAction c;
    c.atS = a.atS;
    c.value = a.value;
    switch (a.kind) {
      case ScriptAction::Kind::kMove:
        c.kind = CursorAction::Kind::kMoveTo;
        break;
      case ScriptAction::Kind::kNudge:
        c.kind = CursorAction::Kind::kMoveBy;
        break;
      case ScriptAction::Kind::kAim:
        c.kind = CursorAction::Kind::kMoveTo;
        for (int i = 0; i < 3; ++i) c.value[i] = trial.targetUnit[i] + a.value[i];
        break;
      case ScriptAction::Kind::kConfirm:
        c.kind = CursorAction::Kind::kConfirm;
        break;
    }
    out.push_back(c);
  }
  queue_.reset(std::move(out));
  return {};
}

}  // namespace dc::study
