#include "study/data/study_store.h"

#include <sqlite3.h>

#include <bit>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <thread>

#include "study/data/protocol.h"
#include "study/data/study_schema.h"
#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::study {
namespace {

static_assert(std::endian::native == std::endian::little,
              "frame intervals are stored as little-endian float32");

}  // namespace

std::string utcNowIso() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return strf("%s.%03dZ", buf, static_cast<int>(ms));
}

Error StudyStore::fail(const db::DbError& e) const {
  return Error{ErrorCode::kDatabase, e.str(), path_, 0};
}

// Propagates a DbError as the store's Error (the border where SQLite's codes become ours).
#define DC_DB_TRY(expr)                                                  \
  do {                                                                   \
    if (auto r_ = (expr); !r_) return std::unexpected(fail(r_.error())); \
  } while (0)

Result<StudyStore> StudyStore::open(const std::string& path, const StoreOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool memory = path == ":memory:";
  const bool exists = memory || fs::exists(path, ec);
  if (!memory && fs::is_directory(path, ec))
    return badInput(path, "is a folder, not a study database file");
  // A device or FIFO would block SQLite's first read or never end: refused like any input.
  if (!memory && exists) {
    if (auto size = fileSize(path); !size) return std::unexpected(size.error());
  }
  if (options.readOnly && !exists) return badInput(path, "database does not exist");
  const fs::path folder = fs::path(path).parent_path();
  if (!exists && !folder.empty() && !fs::is_directory(folder, ec))
    return badInput(path, "folder '" + folder.string() + "' does not exist");
  // Without a -wal file every committed trial is in the main file, and no process has the
  // database open for writing: read it immutable, which needs no -shm (none can be made on a
  // read-only mount) and leaves the folder untouched. With one, read it through the WAL.
  const bool immutable = options.readOnly && !memory && !fs::exists(path + "-wal", ec);
  const auto mode = !options.readOnly ? db::OpenMode::kReadWriteCreate
                    : immutable       ? db::OpenMode::kReadOnlyImmutable
                                      : db::OpenMode::kReadOnly;
  auto d = db::Database::open(path, mode);
  if (!d) return std::unexpected(Error{ErrorCode::kDatabase, d.error().str(), path, 0});
  StudyStore store(std::move(*d), path);
  if (!options.readOnly && store.db_.readOnly()) {
    return std::unexpected(
        Error{ErrorCode::kDatabase, "database is read-only; no trial can be recorded", path, 0});
  }
  // Before anything writes (even the switch to WAL): a damaged file is never written to.
  // The check reads, so it waits for another process's write lock like everything else.
  sqlite3_busy_timeout(store.db_.handle(), options.busyTimeoutMs);
  if (auto r = store.checkSound(); !r) return std::unexpected(r.error());
  if (auto r = store.configure(options); !r) return std::unexpected(r.error());
  if (options.readOnly) {
    auto v = store.schemaVersion();
    if (!v) return std::unexpected(v.error());
    if (*v < 1) return badInput(path, "not a DepthCue study database (no schema_version)");
    if (*v > kStudySchemaVersion) {
      return badInput(path, strf("database schema version %d is newer than this DepthCue (%d)", *v,
                                 kStudySchemaVersion));
    }
    return store;
  }
  if (auto r = store.migrate(); !r) return std::unexpected(r.error());
  return store;
}

Result<void> StudyStore::checkSound() {
  // One row "ok", or rows saying what is wrong (after a "*** in database main ***" heading).
  std::string first;
  auto st = db_.prepare("PRAGMA quick_check");
  auto row = st ? st->step() : db::DbResult<bool>(std::unexpected(st.error()));
  for (; row && *row; row = st->step()) {
    first = st->getText(0);
    if (!first.starts_with("***")) break;
  }
  if (!row) {
    const int code = row.error().primaryCode();
    if (code == SQLITE_NOTADB) return badInput(path_, "is not an SQLite database");
    if (code == SQLITE_CORRUPT)
      return badInput(path_, "database is corrupt (" + row.error().message +
                                 "); nothing was written to it: restore it from a backup");
    return std::unexpected(fail(row.error()));
  }
  if (first == "ok") return {};
  return badInput(path_, "database is corrupt (PRAGMA quick_check: " + first +
                             "); nothing was written to it: restore it from a backup");
}

Result<void> StudyStore::configure(const StoreOptions& options) {
  sqlite3_busy_timeout(db_.handle(), options.busyTimeoutMs);
  DC_DB_TRY(db_.exec("PRAGMA foreign_keys = ON"));
  if (options.readOnly) {
    DC_DB_TRY(db_.exec("PRAGMA query_only = ON"));
    return {};
  }
  // Switching to WAL needs a moment without other writers; the busy handler does not cover
  // it, so retry briefly when another process holds the lock.
  std::optional<std::string> jm;
  for (int attempt = 0;; ++attempt) {
    auto r = db_.queryText("PRAGMA journal_mode = WAL");
    if (r) {
      jm = *r;
      break;
    }
    if (r.error().primaryCode() != SQLITE_BUSY || attempt > 200)
      return std::unexpected(fail(r.error()));
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  if (path_ != ":memory:" && (!jm || *jm != "wal")) {
    return std::unexpected(
        Error{ErrorCode::kDatabase,
              "cannot switch the database to WAL mode (journal_mode is " + jm.value_or("?") + ")",
              path_, 0});
  }
  DC_DB_TRY(db_.exec("PRAGMA synchronous = FULL"));
  if (options.maxPageCount) {
    DC_DB_TRY(db_.exec(
        strf("PRAGMA max_page_count = %lld", static_cast<long long>(*options.maxPageCount))));
  }
  return {};
}

Result<int> StudyStore::schemaVersion() {
  auto has = db_.queryText(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  if (!has) return std::unexpected(fail(has.error()));
  if (!*has || **has == "0") return 0;
  auto v = db_.queryText("SELECT max(version) FROM schema_version");
  if (!v) return std::unexpected(fail(v.error()));
  return *v ? std::stoi(**v) : 0;
}

Result<void> StudyStore::migrate() {
  // A migration that rebuilds a table drops it while other tables refer to it: SQLite's
  // procedure turns foreign keys off outside the transaction and checks them before commit.
  DC_DB_TRY(db_.exec("PRAGMA foreign_keys = OFF"));
  auto r = migrateSteps();
  auto on = db_.exec("PRAGMA foreign_keys = ON");
  if (!r) return r;
  DC_DB_TRY(on);
  return {};
}

Result<void> StudyStore::fillProtocolHashes() {
  auto st =
      db_.prepare("SELECT session_id, protocol_text FROM sessions WHERE protocol_hash IS NULL");
  if (!st) return std::unexpected(fail(st.error()));
  std::vector<std::pair<std::int64_t, std::string>> rows;
  for (;;) {
    auto row = st->step();
    if (!row) return std::unexpected(fail(row.error()));
    if (!*row) break;
    rows.emplace_back(st->getInt64(0), protocolHash(st->getText(1)));
  }
  auto up = db_.prepare("UPDATE sessions SET protocol_hash = ? WHERE session_id = ?");
  if (!up) return std::unexpected(fail(up.error()));
  for (const auto& [id, hash] : rows) {
    up->reset();
    DC_DB_TRY(up->bindAll(hash, id));
    DC_DB_TRY(up->run());
  }
  return {};
}

Result<void> StudyStore::migrateSteps() {
  auto tx = db::Transaction::begin(db_);
  if (!tx) return std::unexpected(fail(tx.error()));
  auto version = schemaVersion();  // read under the write lock: one process migrates
  if (!version) return std::unexpected(version.error());
  if (*version > kStudySchemaVersion) {
    return badInput(path_, strf("database schema version %d is newer than this DepthCue (%d)",
                                *version, kStudySchemaVersion));
  }
  if (*version == kStudySchemaVersion) return {};  // the transaction rolls back: nothing to do
  for (const Migration& m : studyMigrations()) {
    if (m.toVersion <= *version) continue;
    DC_DB_TRY(db_.exec(m.sql));
    if (m.toVersion == 6) {
      if (auto ok = fillProtocolHashes(); !ok) return ok;
    }
    DC_DB_TRY(db_.exec(strf("UPDATE schema_version SET version = %d", m.toVersion)));
  }
  auto fk = db_.queryText("PRAGMA foreign_key_check");
  if (!fk) return std::unexpected(fail(fk.error()));
  if (*fk) {
    return std::unexpected(Error{
        ErrorCode::kDatabase,
        "migration left a row whose reference is missing (table " + **fk + "); nothing was changed",
        path_, 0});
  }
  DC_DB_TRY(tx->commit());
  return {};
}

Result<SessionInfo> StudyStore::startSession(const NewSession& req) {
  auto tx = db::Transaction::begin(db_);
  if (!tx) return std::unexpected(fail(tx.error()));
  auto existing = findSession(req.participantId);
  if (!existing) return std::unexpected(existing.error());
  if (*existing) {
    return badInput(path_, "participant \"" + req.participantId +
                               "\" already has a session (started " + (*existing)->startedAt +
                               "); IDs are never reused: pass --resume to continue it");
  }
  auto any = db_.prepare("SELECT 1 FROM participants WHERE participant_id = ?");
  if (!any) return std::unexpected(fail(any.error()));
  DC_DB_TRY(any->bindAll(req.participantId));
  auto row = any->step();
  if (!row) return std::unexpected(fail(row.error()));
  if (*row) {
    return badInput(path_, "participant \"" + req.participantId + "\" is already enrolled");
  }
  auto next = db_.queryText("SELECT coalesce(max(number), 0) + 1 FROM participants");
  if (!next) return std::unexpected(fail(next.error()));
  SessionInfo s;
  s.participantNumber = std::stoi(next->value_or("1"));
  auto plan = req.makePlan(s.participantNumber);
  if (!plan) return std::unexpected(plan.error());
  s.participantId = req.participantId;
  s.source = req.source;
  s.protocolName = req.protocolName;
  s.protocolDigest = req.protocolDigest;
  s.plan = *plan;
  s.observer = req.observer;
  s.startedAt = utcNowIso();
  s.station = req.station;
  s.protocolHash = req.protocolHash;
  auto ins = db_.prepare(
      "INSERT INTO participants (number, participant_id, source, enrolled_at, station) "
      "VALUES (?,?,?,?,?)");
  if (!ins) return std::unexpected(fail(ins.error()));
  DC_DB_TRY(ins->bindAll(s.participantNumber, s.participantId, s.source, s.startedAt, s.station));
  DC_DB_TRY(ins->run());
  auto ses = db_.prepare(
      "INSERT INTO sessions (participant_number, protocol_name, protocol_digest, protocol_text, "
      "plan, observer, started_at, station, protocol_hash) VALUES (?,?,?,?,?,?,?,?,?)");
  if (!ses) return std::unexpected(fail(ses.error()));
  DC_DB_TRY(ses->bindAll(s.participantNumber, s.protocolName, s.protocolDigest, req.protocolText,
                         s.plan, s.observer, s.startedAt, s.station, s.protocolHash));
  DC_DB_TRY(ses->run());
  s.sessionId = db_.lastInsertRowId();
  DC_DB_TRY(tx->commit());
  return s;
}

Result<SessionInfo> StudyStore::readSession(db::Statement& st) {
  SessionInfo s;
  s.sessionId = st.getInt64(0);
  s.participantNumber = static_cast<int>(st.getInt64(1));
  s.participantId = st.getText(2);
  s.source = st.getText(3);
  s.protocolName = st.getText(4);
  s.protocolDigest = st.getText(5);
  s.plan = st.getText(6);
  s.observer = st.getText(7);
  s.startedAt = st.getText(8);
  if (!st.isNull(9)) s.finishedAt = st.getText(9);
  if (!st.isNull(10)) s.abortedAt = st.getText(10);
  s.station = st.getText(11);
  if (!st.isNull(12)) s.protocolHash = st.getText(12);
  return s;
}

Result<std::optional<SessionInfo>> StudyStore::findSession(const std::string& participantId) {
  // A read-only store is not migrated: before schema 6 no station or hash was stored.
  auto version = schemaVersion();
  if (!version) return std::unexpected(version.error());
  const std::string v6 = *version >= 6 ? "s.station, s.protocol_hash" : "'', NULL";
  auto st = db_.prepare(
      "SELECT s.session_id, p.number, p.participant_id, p.source, s.protocol_name, "
      "s.protocol_digest, s.plan, s.observer, s.started_at, s.finished_at, s.aborted_at, " +
      v6 +
      " FROM sessions s JOIN participants p ON p.number = s.participant_number "
      "WHERE p.participant_id = ? ORDER BY s.session_id");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(participantId));
  auto row = st->step();
  if (!row) return std::unexpected(fail(row.error()));
  if (!*row) return std::optional<SessionInfo>{};
  auto s = readSession(*st);
  if (!s) return std::unexpected(s.error());
  return std::optional<SessionInfo>(std::move(*s));
}

Result<std::vector<int>> StudyStore::completedTrials(std::int64_t sessionId) {
  auto st = db_.prepare("SELECT trial_index FROM trials WHERE session_id = ? ORDER BY trial_index");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(sessionId));
  std::vector<int> out;
  for (;;) {
    auto row = st->step();
    if (!row) return std::unexpected(fail(row.error()));
    if (!*row) break;
    out.push_back(static_cast<int>(st->getInt64(0)));
  }
  return out;
}

Result<void> StudyStore::noteResumed(std::int64_t sessionId) {
  auto st =
      db_.prepare("UPDATE sessions SET resumed_count = resumed_count + 1 WHERE session_id = ?");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(sessionId));
  DC_DB_TRY(st->run());
  return {};
}

Result<void> StudyStore::markAborted(std::int64_t sessionId) {
  auto st = db_.prepare(
      "UPDATE sessions SET aborted_at = ?, aborted_count = aborted_count + 1 WHERE session_id = ?");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(utcNowIso(), sessionId));
  DC_DB_TRY(st->run());
  return {};
}

Result<void> StudyStore::recordTrial(const TrialRecord& t, const FrameTiming& timing) {
  auto tx = db::Transaction::begin(db_);
  if (!tx) return std::unexpected(fail(tx.error()));
  auto st = db_.prepare(
      "INSERT INTO trials (session_id, trial_index, system, cue, is_practice, dataset, feature, "
      "target_x, target_y, target_z, placed_x, placed_y, placed_z, distance, time_s, timed_out, "
      "completed_at, target_cue, stimulus_wait_s, technique, technique_params, "
      "eye_separation_mm, renderer) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(t.sessionId, t.trialIndex, t.system, t.cue, t.isPractice ? 1 : 0, t.dataset,
                        t.feature, t.target[0], t.target[1], t.target[2], t.placed[0], t.placed[1],
                        t.placed[2], t.distance, t.timeS, t.timedOut ? 1 : 0, utcNowIso(),
                        t.targetCue, t.stimulusWaitS, t.technique));
  DC_DB_TRY(t.techniqueParams.empty() ? st->bindNull(21) : st->bind(21, t.techniqueParams));
  DC_DB_TRY(t.eyeSeparationMm ? st->bind(22, *t.eyeSeparationMm) : st->bindNull(22));
  DC_DB_TRY(t.renderer.empty() ? st->bindNull(23) : st->bind(23, t.renderer));
  DC_DB_TRY(st->run());
  double sum = 0.0, mx = 0.0;
  for (float v : timing.intervalsMs) {
    sum += v;
    mx = std::max(mx, static_cast<double>(v));
  }
  const auto n = timing.intervalsMs.size();
  auto ft = db_.prepare(
      "INSERT INTO frame_timing (session_id, trial_index, frame_count, dropped_frames, "
      "refresh_hz, mean_interval_ms, max_interval_ms, intervals_ms) VALUES (?,?,?,?,?,?,?,?)");
  if (!ft) return std::unexpected(fail(ft.error()));
  DC_DB_TRY(ft->bindAll(t.sessionId, t.trialIndex, static_cast<std::int64_t>(n + (n ? 1 : 0)),
                        timing.droppedFrames, timing.refreshHz));
  DC_DB_TRY(n ? ft->bind(6, sum / static_cast<double>(n)) : ft->bindNull(6));
  DC_DB_TRY(n ? ft->bind(7, mx) : ft->bindNull(7));
  DC_DB_TRY(ft->bindBlob(8, std::as_bytes(std::span(timing.intervalsMs))));
  DC_DB_TRY(ft->run());
  DC_DB_TRY(tx->commit());
  return {};
}

Result<void> StudyStore::finishSession(std::int64_t sessionId, const std::string& comments) {
  auto tx = db::Transaction::begin(db_);
  if (!tx) return std::unexpected(fail(tx.error()));
  const std::string now = utcNowIso();
  auto fb = db_.prepare(
      "INSERT INTO feedback (session_id, comments, submitted_at) VALUES (?,?,?) "
      "ON CONFLICT (session_id) DO UPDATE SET comments = excluded.comments, "
      "submitted_at = excluded.submitted_at");
  if (!fb) return std::unexpected(fail(fb.error()));
  DC_DB_TRY(fb->bindAll(sessionId, comments, now));
  DC_DB_TRY(fb->run());
  auto st = db_.prepare("UPDATE sessions SET finished_at = ? WHERE session_id = ?");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(now, sessionId));
  DC_DB_TRY(st->run());
  DC_DB_TRY(tx->commit());
  return {};
}

Result<std::optional<std::string>> StudyStore::feedback(std::int64_t sessionId) {
  auto st = db_.prepare("SELECT comments FROM feedback WHERE session_id = ?");
  if (!st) return std::unexpected(fail(st.error()));
  DC_DB_TRY(st->bindAll(sessionId));
  auto row = st->step();
  if (!row) return std::unexpected(fail(row.error()));
  if (!*row) return std::optional<std::string>{};
  return std::optional<std::string>(st->getText(0));
}

Result<std::vector<TrialRecord>> StudyStore::trialResults() {
  // A read-only store is not migrated: a version-2 file has no target cue (none was shown).
  auto version = schemaVersion();
  if (!version) return std::unexpected(version.error());
  const std::string targetCue = *version >= 3 ? "target_cue" : "'none'";
  const std::string technique =
      *version >= 5 ? "technique, technique_params" : "'plain', NULL";  // plain DVR before
  const std::string station = *version >= 6 ? "station" : "''";
  // Volume trials before version 7 were ray-cast; no eye separation was stored.
  const std::string made = *version >= 7 ? "eye_separation_mm, renderer"
                                         : "NULL, CASE WHEN system = 'volume' THEN 'raycast' END";
  // Each session's display, from the protocol it ran (one parse per session).
  std::map<std::int64_t, DisplayProfile> displays;
  {
    auto ps = db_.prepare("SELECT session_id, protocol_text FROM sessions");
    if (!ps) return std::unexpected(fail(ps.error()));
    for (;;) {
      auto row = ps->step();
      if (!row) return std::unexpected(fail(row.error()));
      if (!*row) break;
      displays.emplace(ps->getInt64(0), storedDisplay(ps->getText(1)));
    }
  }
  auto st = db_.prepare(
      "SELECT participant_id, session_id, system, cue, trial_index, is_practice, target_x, "
      "target_y, target_z, placed_x, placed_y, placed_z, distance, time_s, source, completed_at, "
      "dataset, feature, timed_out, " +
      targetCue + ", " + technique + ", " + station + ", frame_count, dropped_frames, " + made +
      " FROM trial_results ORDER BY session_id, trial_index");
  if (!st) return std::unexpected(fail(st.error()));
  std::vector<TrialRecord> out;
  for (;;) {
    auto row = st->step();
    if (!row) return std::unexpected(fail(row.error()));
    if (!*row) break;
    TrialRecord r;
    r.participantId = st->getText(0);
    r.sessionId = st->getInt64(1);
    r.system = st->getText(2);
    r.cue = st->getText(3);
    r.trialIndex = static_cast<int>(st->getInt64(4));
    r.isPractice = st->getInt64(5) != 0;
    for (int i = 0; i < 3; ++i) {
      r.target[i] = st->getDouble(6 + i);
      r.placed[i] = st->getDouble(9 + i);
    }
    r.distance = st->getDouble(12);
    r.timeS = st->getDouble(13);
    r.source = st->getText(14);
    r.completedAt = st->getText(15);
    r.dataset = st->getText(16);
    r.feature = st->getText(17);
    r.timedOut = st->getInt64(18) != 0;
    r.targetCue = st->getText(19);
    r.technique = st->getText(20);
    r.techniqueParams = st->isNull(21) ? "" : st->getText(21);
    r.station = st->getText(22);
    if (!st->isNull(23)) r.frameCount = static_cast<int>(st->getInt64(23));
    if (!st->isNull(24)) r.droppedFrames = static_cast<int>(st->getInt64(24));
    if (!st->isNull(25)) r.eyeSeparationMm = st->getDouble(25);
    r.renderer = st->isNull(26) ? "" : st->getText(26);
    auto d = displays.find(r.sessionId);
    if (d != displays.end()) {
      r.screenWidthMm = d->second.screenWidthMm;
      r.viewingDistanceMm = d->second.viewingDistanceMm;
      r.parallaxBudgetDeg = d->second.parallaxBudgetDeg;
      r.stereoOutput = std::string(toName(kStereoOutputNames, d->second.stereoOutput));
    }
    out.push_back(std::move(r));
  }
  return out;
}

Result<std::string> StudyStore::integrityCheck() {
  auto r = db_.queryText("PRAGMA integrity_check");
  if (!r) return std::unexpected(fail(r.error()));
  return r->value_or("");
}

}  // namespace dc::study
