// The study database: schema (versioned, migrated explicitly), participants, sessions, trials,
// frame timing and feedback, with the DESIGN.md contract (WAL, synchronous=FULL, foreign keys,
// one transaction per trial) and the trial_results view read back for analysis.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "study/data/database.h"
#include "study/data/trial_record.h"
#include "volume/base/result.h"

namespace dc::study {

inline constexpr int kStudySchemaVersion = 7;

struct StoreOptions {
  bool readOnly = false;                     // analysis opens the database read-only
  int busyTimeoutMs = 15000;                 // another process holding the write lock
  std::optional<std::int64_t> maxPageCount;  // caps the file (simulates a full disk in tests)
};

struct SessionInfo {
  std::int64_t sessionId = 0;
  int participantNumber = 0;  // enrolment order, 1-based: picks the Latin-square row
  std::string participantId;
  std::string source;  // "human" | "scripted"
  std::string protocolName;
  std::string protocolDigest;
  std::string plan;      // JSON of the ordered trial list, fixed when the session starts
  std::string observer;  // who answered: "viewer", "script:FILE", "simulated:seed=N"
  std::string startedAt;
  std::optional<std::string> finishedAt;
  std::optional<std::string> abortedAt;  // the last time it was ended early
  std::string station;                   // where it ran ("" where none was named)
  std::string protocolHash;              // protocolHash of its protocol ("" before schema 6)
};

// What startSession needs; the plan is made once the participant number is known.
struct NewSession {
  std::string participantId;
  std::string source;
  std::string protocolName;
  std::string protocolDigest;
  std::string protocolText;
  std::string observer;
  std::function<Result<std::string>(int participantNumber)> makePlan;
  std::string station = {};       // `study run --station` ("" where none was named)
  std::string protocolHash = {};  // protocolHash(protocolText)
};

struct FrameTiming {
  std::vector<float> intervalsMs;  // between consecutive presented frames
  int droppedFrames = 0;
  double refreshHz = 0.0;
};

class StudyStore {
 public:
  // Opens (creating when writable) and migrates to kStudySchemaVersion; a database from a
  // newer DepthCue, or one that cannot be written when writing was asked, is refused here.
  // Bad input (exit 2, naming the file): a folder, a missing folder (or a missing file when
  // reading), a file that is not SQLite, and a database that fails PRAGMA quick_check, which
  // runs before anything is written. Read-only opens of a database without a -wal file are
  // immutable (no -shm, no locks: they work on a read-only mount and change nothing).
  [[nodiscard]] static Result<StudyStore> open(const std::string& path,
                                               const StoreOptions& options = {});

  // Enrols a new participant and writes the session record, in one transaction. An ID that
  // already exists is refused (IDs are never overwritten; resume instead).
  [[nodiscard]] Result<SessionInfo> startSession(const NewSession& request);
  [[nodiscard]] Result<std::optional<SessionInfo>> findSession(const std::string& participantId);
  [[nodiscard]] Result<std::vector<int>> completedTrials(std::int64_t sessionId);
  [[nodiscard]] Result<void> noteResumed(std::int64_t sessionId);
  // The session was ended early on purpose (it stays unfinished: --resume continues it).
  [[nodiscard]] Result<void> markAborted(std::int64_t sessionId);

  // One trial and its frame timing in one transaction, committed (durably) on return
  // (participantId, source and completedAt of the record are not read: the database has them).
  [[nodiscard]] Result<void> recordTrial(const TrialRecord& trial, const FrameTiming& timing);
  [[nodiscard]] Result<void> finishSession(std::int64_t sessionId, const std::string& feedback);
  [[nodiscard]] Result<std::optional<std::string>> feedback(std::int64_t sessionId);

  // The trial_results view, ordered by session and trial.
  [[nodiscard]] Result<std::vector<TrialRecord>> trialResults();
  [[nodiscard]] Result<std::string> integrityCheck();  // "ok" when sound
  [[nodiscard]] Result<int> schemaVersion();

  [[nodiscard]] db::Database& database() { return db_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  StudyStore(db::Database db, std::string path) : db_(std::move(db)), path_(std::move(path)) {}
  [[nodiscard]] Error fail(const db::DbError& e) const;
  [[nodiscard]] Result<void> checkSound();
  [[nodiscard]] Result<void> configure(const StoreOptions& options);
  [[nodiscard]] Result<void> migrate();
  [[nodiscard]] Result<void> migrateSteps();
  [[nodiscard]] Result<void> fillProtocolHashes();  // schema 6: sessions stored before it
  [[nodiscard]] Result<SessionInfo> readSession(db::Statement& st);

  db::Database db_;
  std::string path_;
};

// Current UTC time as ISO 8601 with milliseconds: 2026-12-12T09:44:46.123Z.
[[nodiscard]] std::string utcNowIso();

}  // namespace dc::study
