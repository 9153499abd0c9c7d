#include "study/run/trial_runner.h"

#include <algorithm>
#include <cmath>

#include "study/run/session_stop.h"
#include "volume/base/format.h"

namespace dc::study {

double unitCubeDistance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

int droppedFrames(double intervalS, double refreshHz) {
  if (!(intervalS > 0) || !(refreshHz > 0)) return 0;
  const double periods = intervalS * refreshHz;
  if (periods < 1.5) return 0;
  return static_cast<int>(std::lround(std::min(periods, 1e6))) - 1;
}

namespace {

void apply(const CursorAction& a, std::array<double, 3>& cursor) {
  for (int i = 0; i < 3; ++i) {
    const double v = a.kind == CursorAction::Kind::kMoveBy ? cursor[i] + a.value[i] : a.value[i];
    cursor[i] = std::clamp(std::isfinite(v) ? v : cursor[i], 0.0, 1.0);
  }
}

}  // namespace

Result<TrialOutcome> runTrial(StimulusPresenter& presenter, const TrialStimulus& stimulus,
                              double timeLimitS) {
  using clock = std::chrono::steady_clock;
  if (auto r = presenter.beginTrial(stimulus); !r) return std::unexpected(r.error());
  TrialOutcome out;
  out.timing.refreshHz = presenter.refreshHz();
  std::array<double, 3> cursor = stimulus.cursorStart;
  clock::time_point first, last;
  bool confirmPending = false;
  // Guards against a presenter whose clock does not advance: 10^5 frames in a row at one time,
  // or more frames than 100 kHz would show in the time limit. A window without vsync presents
  // far faster than its refresh rate (llvmpipe under Xvfb: ~900 Hz), and a trial timing out
  // there must end as timed out, not as an error.
  constexpr std::int64_t kMaxStalled = 100000;
  const double maxFrames = timeLimitS * 1e5 + 1e5;
  std::int64_t stalled = 0;
  for (std::int64_t frame = 0;; ++frame) {
    auto shown = presenter.presentFrame(cursor);
    if (!shown) {
      presenter.endTrial();
      return std::unexpected(shown.error());
    }
    if (frame == 0) {
      first = *shown;
    } else {
      stalled = *shown > last ? 0 : stalled + 1;
      const double dt = std::chrono::duration<double>(*shown - last).count();
      out.timing.intervalsMs.push_back(static_cast<float>(dt * 1000.0));
      out.timing.droppedFrames += droppedFrames(dt, out.timing.refreshHz);
    }
    last = *shown;
    const double elapsed = std::chrono::duration<double>(last - first).count();
    bool confirmed = confirmPending;
    for (const CursorAction& a : presenter.pollInput()) {
      if (confirmed) break;
      if (a.kind == CursorAction::Kind::kConfirm) {
        confirmed = true;
        break;
      }
      apply(a, cursor);
    }
    if (stopRequested() || presenter.endRequested()) {
      presenter.endTrial();
      out.aborted = true;
      return out;
    }
    if (confirmed && frame == 0) {  // never in the poll of the first frame: at the next one
      confirmPending = true;
      confirmed = false;
    }
    if (confirmed || elapsed >= timeLimitS) {
      out.timedOut = !confirmed;
      out.timeS = elapsed;
      break;
    }
    if (stalled > kMaxStalled || static_cast<double>(frame) > maxFrames) {
      presenter.endTrial();
      return makeError(ErrorCode::kInternal, "the presenter's clock does not advance");
    }
  }
  presenter.endTrial();
  out.placedUnit = cursor;
  return out;
}

std::vector<BlockInfo> blocksOf(const SessionPlan& plan) {
  std::vector<BlockInfo> out;
  int count = 0;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    const PlannedTrial& t = plan.trials[i];
    if (i == 0 || t.system != plan.trials[i - 1].system || t.cue != plan.trials[i - 1].cue) ++count;
    out.push_back({count, 0, t.system, t.cue, false});
  }
  for (BlockInfo& b : out) b.count = count;
  return out;
}

namespace {

Result<RunSummary> aborted(StudyStore& store, const ActiveSession& session, RunSummary summary) {
  if (auto ok = store.markAborted(session.info.sessionId); !ok) return std::unexpected(ok.error());
  summary.aborted = true;
  return summary;
}

}  // namespace

Result<RunSummary> runSession(StudyStore& store, ActiveSession& session, const Protocol& protocol,
                              StimulusPresenter& presenter, const RunOptions& options) {
  RunSummary summary;
  summary.trialsTotal = static_cast<int>(session.plan.trials.size());
  int done = summary.trialsTotal - static_cast<int>(session.remaining.size());
  std::vector<TrialStimulus> stimuli;
  for (int index : session.remaining) {
    const PlannedTrial& trial = session.plan.trials.at(index);
    const SystemSpec* sys = nullptr;
    for (const auto& s : protocol.systems) {
      if (s.system == trial.system) sys = &s;
    }
    const DatasetSpec* ds = protocol.dataset(trial.dataset);
    if (!sys || !ds) {
      return badInput(protocol.file, "the session's trial " + std::to_string(index) +
                                         " needs a system or data set this protocol lacks");
    }
    stimuli.push_back(
        {protocol, *sys, *ds, trial, protocol.trials.cursorStart, index + 1, summary.trialsTotal});
  }
  if (auto ok = presenter.prepareSession(stimuli); !ok) return std::unexpected(ok.error());
  const std::vector<BlockInfo> blocks = blocksOf(session.plan);
  int shownBlock = 0;
  for (const TrialStimulus& stim : stimuli) {
    if (stopRequested() || presenter.endRequested()) return aborted(store, session, summary);
    const PlannedTrial& trial = stim.trial;
    const int index = stim.number - 1;
    BlockInfo block = blocks.at(index);
    if (block.number != shownBlock) {
      block.first = shownBlock == 0;
      shownBlock = block.number;
      if (auto ok = presenter.startBlock(block); !ok) return std::unexpected(ok.error());
      if (stopRequested() || presenter.endRequested()) return aborted(store, session, summary);
    }
    auto outcome = runTrial(presenter, stim, protocol.trials.timeLimitS);
    if (!outcome) return std::unexpected(outcome.error());
    if (outcome->aborted) return aborted(store, session, summary);
    TrialRecord r;
    r.sessionId = session.info.sessionId;
    r.trialIndex = trial.index;
    r.system = std::string(toString(trial.system));
    r.cue = std::string(toString(trial.cue));
    r.isPractice = trial.isPractice;
    r.dataset = trial.dataset;
    r.feature = trial.feature;
    r.target = trial.targetUnit;
    r.placed = outcome->placedUnit;
    r.distance = unitCubeDistance(r.target, r.placed);
    r.timeS = outcome->timeS;
    r.timedOut = outcome->timedOut;
    r.targetCue = std::string(toString(protocol.trials.targetCue));
    if (r.system == "volume") {
      r.technique = std::string(toName(kVolumeTechniqueNames, stim.system.volume.technique.name));
      r.techniqueParams = stim.system.volume.technique.paramsJson();
      if (auto used = presenter.lastRenderer(); used && !used->empty()) r.renderer = *used;
    } else {
      r.renderer.clear();  // X-ray images are shown as they are
    }
    r.stimulusWaitS = presenter.lastStimulusWaitS();
    r.eyeSeparationMm = presenter.lastEyeSeparationMm();
    // Committed before the next trial is shown; on failure nothing more is shown.
    if (auto saved = store.recordTrial(r, outcome->timing); !saved) {
      Error e = saved.error();
      e.message =
          strf("trial %d of %d was not saved, session stopped: ", index + 1, summary.trialsTotal) +
          e.message;
      return std::unexpected(e);
    }
    ++done;
    ++summary.trialsRun;
    if (options.committed)
      options.committed({trial, *outcome, r.distance, done, summary.trialsTotal});
    if (trial.isPractice) {
      if (auto ok = presenter.showPracticeTarget(stim, r.placed); !ok)
        return std::unexpected(ok.error());
    }
  }
  if (stopRequested() || presenter.endRequested()) return aborted(store, session, summary);
  summary.feedback = presenter.collectFeedback(protocol.feedbackPrompt);
  if (auto f = finishSession(store, session, summary.feedback); !f)
    return std::unexpected(f.error());
  return summary;
}

}  // namespace dc::study
