// Starting and resuming a participant's session: IDs are never overwritten, the session record
// (with its plan) is written before the first trial, and a resume picks up at the first
// unfinished trial of the same protocol and the same kind of participant.
#pragma once

#include <cstdint>
#include <memory>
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
  std::string station = {};  // a new session's station (checkStationName); "": none named
};

// A station name (`study run --station`, `study merge --station`): 1 to 32 letters, digits,
// '-' or '_', so it reads the same in file names, CSV and tables.
[[nodiscard]] Result<void> checkStationName(const std::string& name, const std::string& option);

// Holds a session for one process: an open-file-description lock (F_OFD_SETLK) on one byte of
// the database file far above SQLite's own lock bytes, so other processes that try the same
// session are refused at once. The system drops it when the process ends however it ends, so
// an interrupted session can be resumed straight away. Within a process the lock is shared,
// and releasing it unlocks the byte but keeps the file's descriptor open (one per file).
class SessionLock {
 public:
  // Null for ":memory:" (no other process can see it); a bad-input error naming the file
  // when another process holds the session.
  [[nodiscard]] static Result<std::shared_ptr<const SessionLock>> acquire(
      const std::string& dbPath, std::int64_t sessionId, const std::string& participantId);
  SessionLock(const SessionLock&) = delete;
  SessionLock& operator=(const SessionLock&) = delete;
  ~SessionLock();

 private:
  SessionLock(int fd, std::int64_t sessionId, int pid)
      : fd_(fd), sessionId_(sessionId), pid_(pid) {}
  int fd_ = -1;  // not owned: kept open until the process ends
  std::int64_t sessionId_ = 0;
  int pid_ = 0;  // the process that took it
};

struct ActiveSession {
  SessionInfo info;
  SessionPlan plan;
  std::vector<int> remaining;  // trial indices still to run, ascending
  bool resumed = false;
  std::shared_ptr<const SessionLock> lock;  // null for ":memory:"
};

// Refuses an empty ID or one with control characters (they would corrupt exports and logs).
[[nodiscard]] Result<void> checkParticipantId(const std::string& id);

// Takes the session's lock (SessionLock) before a resume writes anything, and right after a
// new session is recorded.
[[nodiscard]] Result<ActiveSession> openSession(StudyStore& store, const Protocol& protocol,
                                                const SessionRequest& request);

// Stores the end-of-session comments and marks the session finished.
[[nodiscard]] Result<void> finishSession(StudyStore& store, const ActiveSession& session,
                                         const std::string& feedback);

}  // namespace dc::study
