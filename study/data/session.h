// Starting and resuming a participant's session: IDs are never overwritten, the session record
// (with its plan) is written before the first trial, and a resume picks up at the first
// unfinished trial of the same protocol and the same kind of participant.
#pragma once

#include <string>
#include <vector>

#include "study/data/protocol.h"
#include "study/data/session_plan.h"
#include "study/data/study_store.h"

namespace dc::study {

struct SessionRequest {
  std::string participantId;  // stored verbatim
  std::string source;         // "human" | "scripted"
  std::string observer;       // Observer::describe(), or "viewer" for a person
  bool resume = false;
};

struct ActiveSession {
  SessionInfo info;
  SessionPlan plan;
  std::vector<int> remaining;  // trial indices still to run, ascending
  bool resumed = false;
};

// Refuses an empty ID or one with control characters (they would corrupt exports and logs).
[[nodiscard]] Result<void> checkParticipantId(const std::string& id);

[[nodiscard]] Result<ActiveSession> openSession(StudyStore& store, const Protocol& protocol,
                                                const SessionRequest& request);

// Stores the end-of-session comments and marks the session finished.
[[nodiscard]] Result<void> finishSession(StudyStore& store, const ActiveSession& session,
                                         const std::string& feedback);

}  // namespace dc::study
