// Runs marker-placement trials through a StimulusPresenter and stores each one: the clock
// starts at the first presented frame (a confirm polled with that frame counts at the next, so
// no trial has time 0), and every trial is committed in its own transaction before the next
// trial is shown. A storage failure stops the session there.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "study/data/session.h"
#include "study/data/study_store.h"
#include "study/run/stimulus_presenter.h"

namespace dc::study {

struct TrialOutcome {
  std::array<double, 3> placedUnit{};
  double timeS = 0.0;  // first presented frame → the frame on which the confirm arrived
  bool timedOut = false;
  bool aborted = false;  // the session was asked to end during the trial: nothing to store
  FrameTiming timing;
};

// Euclidean distance of two unit-cube points (seed 004 Table 4's accuracy).
[[nodiscard]] double unitCubeDistance(const std::array<double, 3>& a,
                                      const std::array<double, 3>& b);

// Frames lost in an interval: an interval of k refresh periods (k ≥ 1.5) drops round(k) − 1.
[[nodiscard]] int droppedFrames(double intervalS, double refreshHz);

[[nodiscard]] Result<TrialOutcome> runTrial(StimulusPresenter& presenter,
                                            const TrialStimulus& stimulus, double timeLimitS);

struct TrialProgress {
  const PlannedTrial& trial;
  const TrialOutcome& outcome;
  double distance;
  int done;   // trials of the session now stored
  int total;  // trials in the session
};

struct RunOptions {
  std::function<void(const TrialProgress&)> committed;  // after each trial's commit
};

struct RunSummary {
  int trialsRun = 0;
  int trialsTotal = 0;
  std::string feedback;
  bool aborted = false;  // ended early (Esc, SIGINT, SIGTERM): marked aborted, resumable
};

// Where each trial of a plan stands in its blocks (runs of one system and cue).
[[nodiscard]] std::vector<BlockInfo> blocksOf(const SessionPlan& plan);

// Prepares the remaining trials' stimuli, runs them in order (a block screen before each block,
// the true target after each practice trial), then collects the feedback and closes it. A stop
// (session_stop.h) ends it after the last committed trial, the session marked aborted.
[[nodiscard]] Result<RunSummary> runSession(StudyStore& store, ActiveSession& session,
                                            const Protocol& protocol, StimulusPresenter& presenter,
                                            const RunOptions& options = {});

}  // namespace dc::study
