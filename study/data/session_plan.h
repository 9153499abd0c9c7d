// The ordered list of trials of one participant's session, fixed when the session starts and
// stored with it (so a resumed session runs exactly the trials it began with).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "study/data/protocol.h"
#include "volume/base/result.h"

namespace dc::study {

struct PlannedTrial {
  int index = 0;  // position in the session, 0-based: the trial_index stored
  StudySystem system = StudySystem::kVolume;
  Cue cue = Cue::kStereo;
  bool isPractice = false;
  std::string dataset;
  std::string feature;
  std::array<double, 3> targetUnit{};
};

struct SessionPlan {
  int participantNumber = 0;
  std::vector<StudySystem> systemOrder;
  std::vector<Cue> cueOrder;  // from the balanced Latin square row of the participant
  std::vector<PlannedTrial> trials;
};

// Systems in their order; within each, the cue conditions in Latin-square order; within each
// condition the practice trials, then per_condition trials cycling through the data set's
// features (shuffled per participant and condition when the protocol asks). Every data set
// used must have its features resolved (not empty).
[[nodiscard]] Result<SessionPlan> makeSessionPlan(const Protocol& protocol, int participantNumber);

[[nodiscard]] std::string planToJson(const SessionPlan& plan);
[[nodiscard]] Result<SessionPlan> planFromJson(const std::string& text);

}  // namespace dc::study
