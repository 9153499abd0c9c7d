// The study database contract: pragmas, schema version and migration, the trial_results view,
// verbatim participant IDs, no second session of an ID, and errors that lose nothing.
#include "study/data/study_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "study/data/protocol.h"
#include "study/data/study_schema.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

std::string freshPath(const std::string& name) {
  const auto p = std::filesystem::path(::testing::TempDir()) /
                 strf("dc_store_%d_%s.sqlite", static_cast<int>(getpid()), name.c_str());
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p.string();
}

NewSession newSession(const std::string& id, const std::string& source = "scripted") {
  NewSession n{id, source, "test", "digest", "{}", "simulated:seed=1", {}, "", "hash"};
  n.makePlan = [](int number) -> Result<std::string> {
    return strf("{\"participant_number\":%d}", number);
  };
  return n;
}

TrialRecord trial(std::int64_t session, int index) {
  TrialRecord t;
  t.sessionId = session;
  t.trialIndex = index;
  t.system = index % 2 ? "xray" : "volume";
  t.cue = "stereo";
  t.dataset = "head";
  t.feature = "bead1";
  t.target = {0.1, 0.2, 0.3};
  t.placed = {0.1, 0.2, 0.35};
  t.distance = 0.05;
  t.timeS = 12.5 + index;
  return t;
}

FrameTiming timing(std::size_t frames) {
  FrameTiming f;
  f.intervalsMs.assign(frames, 16.7f);
  f.refreshHz = 60;
  return f;
}

TEST(StudyStore, OpensWithTheContractPragmas) {
  // WAL, synchronous=FULL, foreign keys on, busy timeout, and the current schema version.
  const std::string path = freshPath("pragmas");
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s) << s.error().str();
  auto& db = s->database();
  EXPECT_EQ(db.queryText("PRAGMA journal_mode")->value(), "wal");
  EXPECT_EQ(db.queryText("PRAGMA synchronous")->value(), "2");
  EXPECT_EQ(db.queryText("PRAGMA foreign_keys")->value(), "1");
  EXPECT_NE(db.queryText("PRAGMA busy_timeout")->value(), "0");
  EXPECT_EQ(s->schemaVersion().value(), kStudySchemaVersion);
}

TEST(StudyStore, TrialResultsViewHasTheDesignColumns) {
  // The view begins with exactly the DESIGN.md columns, in order.
  auto s = StudyStore::open(freshPath("view"));
  ASSERT_TRUE(s);
  auto st = s->database().prepare("SELECT name FROM pragma_table_info('trial_results')");
  ASSERT_TRUE(st);
  std::vector<std::string> cols;
  while (st->step().value_or(false)) cols.push_back(st->getText(0));
  const std::vector<std::string> want{"participant_id", "session_id",  "system",   "cue",
                                      "trial_index",    "is_practice", "target_x", "target_y",
                                      "target_z",       "placed_x",    "placed_y", "placed_z",
                                      "distance",       "time_s",      "source",   "completed_at"};
  ASSERT_GE(cols.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(cols.begin(), cols.begin() + want.size()), want);
  // ... and carries the other DESIGN.md columns, the station of merged studies among them.
  for (const char* c :
       {"dataset", "feature", "timed_out", "frame_count", "dropped_frames", "station"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
}

TEST(StudyStore, MigratesVersionOneKeepingData) {
  // A version-1 file gains frame timing and the extended view; its trials survive.
  const std::string path = freshPath("migrate");
  {
    auto d = db::Database::open(path, db::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->exec(studyMigrations()[0].sql));
    ASSERT_TRUE(d->exec("UPDATE schema_version SET version = 1"));
    ASSERT_TRUE(d->exec(
        "INSERT INTO participants VALUES (1, 'old', 'human', 't');"
        "INSERT INTO sessions (participant_number, protocol_name, protocol_digest, protocol_text,"
        " plan, observer, started_at) VALUES (1, 'p', 'd', '{}', '{}', 'viewer', 't');"
        "INSERT INTO trials VALUES (1, 0, 'xray', 'motion', 0, 'head', 'bead1', 0.1, 0.1, 0.1,"
        " 0.2, 0.1, 0.1, 0.1, 30.0, 0, 't')"));
  }
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->schemaVersion().value(), kStudySchemaVersion);
  auto rows = s->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].participantId, "old");
  EXPECT_EQ((*rows)[0].source, "human");
  EXPECT_EQ((*rows)[0].targetCue, "none");  // stored before target cues: none was shown
  EXPECT_TRUE(s->database().exec("SELECT frame_count, dropped_frames FROM trial_results"));
}

TEST(StudyStore, EachTrialKeepsItsTargetCue) {
  // The target cue a trial ran with is stored with it and read back; an unknown one is refused.
  auto s = StudyStore::open(freshPath("target-cue"));
  ASSERT_TRUE(s);
  auto ses = s->startSession(newSession("p1"));
  ASSERT_TRUE(ses) << ses.error().str();
  TrialRecord a = trial(ses->sessionId, 0), b = trial(ses->sessionId, 1);
  a.targetCue = "highlight";
  b.targetCue = "text";
  ASSERT_TRUE(s->recordTrial(a, timing(3)));
  ASSERT_TRUE(s->recordTrial(b, timing(3)));
  auto rows = s->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0].targetCue, "highlight");
  EXPECT_EQ((*rows)[1].targetCue, "text");
  TrialRecord c = trial(ses->sessionId, 2);
  c.targetCue = "glow";
  EXPECT_FALSE(s->recordTrial(c, timing(3)));
}

TEST(StudyStore, ReadOnlyVersionTwoFileReadsWithoutTargetCue) {
  // Analysis opens an unmigrated version-2 file read-only: its trials read back with cue 'none'.
  const std::string path = freshPath("v2-readonly");
  {
    auto d = db::Database::open(path, db::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->exec(studyMigrations()[0].sql));
    ASSERT_TRUE(d->exec(studyMigrations()[1].sql));
    ASSERT_TRUE(d->exec("UPDATE schema_version SET version = 2"));
    ASSERT_TRUE(d->exec(
        "INSERT INTO participants VALUES (1, 'old', 'human', 't');"
        "INSERT INTO sessions (participant_number, protocol_name, protocol_digest, protocol_text,"
        " plan, observer, started_at) VALUES (1, 'p', 'd', '{}', '{}', 'viewer', 't');"
        "INSERT INTO trials VALUES (1, 0, 'xray', 'motion', 0, 'head', 'bead1', 0.1, 0.1, 0.1,"
        " 0.2, 0.1, 0.1, 0.1, 30.0, 0, 't')"));
  }
  StoreOptions ro;
  ro.readOnly = true;
  auto s = StudyStore::open(path, ro);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->schemaVersion().value(), 2);
  auto rows = s->trialResults();
  ASSERT_TRUE(rows) << rows.error().str();
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].targetCue, "none");
}

TEST(StudyStore, MigratesVersionFourToTechniquesKeepingData) {
  // Version 5 adds each trial's volume technique: version-4 trials read back as plain DVR,
  // new trials keep their technique and parameters, an unknown technique is refused.
  const std::string path = freshPath("v4-technique");
  {
    auto d = db::Database::open(path, db::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(d->exec(studyMigrations()[i].sql));
    ASSERT_TRUE(d->exec("UPDATE schema_version SET version = 4"));
    ASSERT_TRUE(d->exec(
        "INSERT INTO participants VALUES (1, 'old', 'human', 't');"
        "INSERT INTO sessions (participant_number, protocol_name, protocol_digest, protocol_text,"
        " plan, observer, started_at) VALUES (1, 'p', 'd', '{}', '{}', 'viewer', 't');"
        "INSERT INTO trials (session_id, trial_index, system, cue, is_practice, dataset, feature,"
        " target_x, target_y, target_z, placed_x, placed_y, placed_z, distance, time_s,"
        " timed_out, completed_at, target_cue) VALUES (1, 0, 'volume', 'motion', 0, 'head',"
        " 'bead1', 0.1, 0.1, 0.1, 0.2, 0.1, 0.1, 0.1, 30.0, 0, 't', 'text')"));
  }
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->schemaVersion().value(), kStudySchemaVersion);
  TrialRecord region = trial(1, 2);
  region.technique = "region";
  region.techniqueParams = R"({"r0":0.25})";
  ASSERT_TRUE(s->recordTrial(region, timing(2)));
  auto rows = s->trialResults();
  ASSERT_TRUE(rows) << rows.error().str();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0].technique, "plain");
  EXPECT_EQ((*rows)[0].techniqueParams, "");
  EXPECT_EQ((*rows)[0].targetCue, "text");
  EXPECT_EQ((*rows)[1].technique, "region");
  EXPECT_EQ((*rows)[1].techniqueParams, R"({"r0":0.25})");
  TrialRecord odd = trial(1, 3);
  odd.technique = "blur";
  EXPECT_FALSE(s->recordTrial(odd, timing(2)));
}

TEST(StudyStore, MigratesVersionFiveToStationsAndProtocolHashes) {
  // Version 6 keeps a v5 file's rows, gives its sessions no station and the hash of their
  // protocol's canonical content, and keys participants by (station, ID).
  const std::string path = freshPath("v5-station");
  const std::string text = R"({"name": "p",  "version": 1})";
  {
    auto d = db::Database::open(path, db::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(d->exec(studyMigrations()[i].sql));
    ASSERT_TRUE(d->exec("UPDATE schema_version SET version = 5"));
    auto ins = d->prepare(
        "INSERT INTO sessions (participant_number, protocol_name, protocol_digest, protocol_text,"
        " plan, observer, started_at) VALUES (1, 'p', 'd', ?, '{}', 'viewer', 't')");
    ASSERT_TRUE(d->exec("INSERT INTO participants VALUES (1, 'old', 'human', 't')"));
    ASSERT_TRUE(ins && ins->bindAll(text) && ins->run());
    ASSERT_TRUE(d->exec(
        "INSERT INTO trials (session_id, trial_index, system, cue, is_practice, dataset, feature,"
        " target_x, target_y, target_z, placed_x, placed_y, placed_z, distance, time_s,"
        " timed_out, completed_at) VALUES (1, 0, 'volume', 'motion', 0, 'head', 'bead1', 0.1,"
        " 0.1, 0.1, 0.2, 0.1, 0.1, 0.1, 30.0, 0, 't')"));
  }
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->schemaVersion().value(), kStudySchemaVersion);
  EXPECT_EQ(s->integrityCheck().value(), "ok");
  EXPECT_FALSE(s->database().queryText("PRAGMA foreign_key_check").value().has_value());
  auto old = s->findSession("old");
  ASSERT_TRUE(old && *old);
  EXPECT_EQ((*old)->station, "");
  // Layout and key order do not change the hash; a value does.
  EXPECT_EQ((*old)->protocolHash, protocolHash(R"({"version":1,"name":"p"})"));
  EXPECT_NE((*old)->protocolHash, protocolHash(R"({"version":1,"name":"q"})"));
  auto rows = s->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].participantId, "old");
  EXPECT_EQ((*rows)[0].station, "");
  // The same ID at another station is a different participant; at the same one it is refused.
  EXPECT_TRUE(s->database().exec(
      "INSERT INTO participants (number, participant_id, source, enrolled_at, station) "
      "VALUES (2, 'old', 'human', 't', 'b')"));
  EXPECT_FALSE(s->database().exec(
      "INSERT INTO participants (number, participant_id, source, enrolled_at, station) "
      "VALUES (3, 'old', 'human', 't', 'b')"));
  // A new session stores its station and hash.
  NewSession n = newSession("new");
  n.station = "lab-2";
  auto ses = s->startSession(n);
  ASSERT_TRUE(ses) << ses.error().str();
  auto back = s->findSession("new");
  ASSERT_TRUE(back && *back);
  EXPECT_EQ((*back)->station, "lab-2");
  EXPECT_EQ((*back)->protocolHash, "hash");
}

TEST(StudyStore, MigratesVersionSixToEyeSeparationAndRenderer) {
  // Version 7 stores each trial's eye separation and renderer: version-6 volume trials read
  // back as ray-cast with no separation, X-ray trials with neither; new trials keep theirs, and
  // an unknown renderer is refused.
  const std::string path = freshPath("v6-renderer");
  {
    auto d = db::Database::open(path, db::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    for (int i = 0; i < 6; ++i) ASSERT_TRUE(d->exec(studyMigrations()[i].sql));
    ASSERT_TRUE(d->exec("UPDATE schema_version SET version = 6"));
    ASSERT_TRUE(d->exec(
        "INSERT INTO participants VALUES (1, 'old', 'human', 't', '');"
        "INSERT INTO sessions (participant_number, protocol_name, protocol_digest, protocol_text,"
        " plan, observer, started_at) VALUES (1, 'p', 'd', '{}', '{}', 'viewer', 't');"
        "INSERT INTO trials (session_id, trial_index, system, cue, is_practice, dataset, feature,"
        " target_x, target_y, target_z, placed_x, placed_y, placed_z, distance, time_s,"
        " timed_out, completed_at) VALUES (1, 0, 'volume', 'stereo', 0, 'head', 'bead1', 0.1,"
        " 0.1, 0.1, 0.2, 0.1, 0.1, 0.1, 30.0, 0, 't'), (1, 1, 'xray', 'stereo', 0, 'head',"
        " 'bead1', 0.1, 0.1, 0.1, 0.2, 0.1, 0.1, 0.1, 30.0, 0, 't')"));
  }
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->schemaVersion().value(), kStudySchemaVersion);
  EXPECT_EQ(s->integrityCheck().value(), "ok");
  TrialRecord live = trial(1, 2);  // volume
  live.renderer = "stack";
  live.eyeSeparationMm = 41.25;
  ASSERT_TRUE(s->recordTrial(live, timing(2)));
  auto rows = s->trialResults();
  ASSERT_TRUE(rows) << rows.error().str();
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[0].renderer, "raycast");
  EXPECT_FALSE((*rows)[0].eyeSeparationMm);
  EXPECT_EQ((*rows)[1].renderer, "");
  EXPECT_FALSE((*rows)[1].eyeSeparationMm);
  EXPECT_EQ((*rows)[2].renderer, "stack");
  ASSERT_TRUE((*rows)[2].eyeSeparationMm);
  EXPECT_EQ(*(*rows)[2].eyeSeparationMm, 41.25);
  TrialRecord odd = trial(1, 4);
  odd.renderer = "photon";
  EXPECT_FALSE(s->recordTrial(odd, timing(2)));
}

TEST(StudyStore, RefusesANewerSchema) {
  // A file from a newer DepthCue is refused, not silently downgraded.
  const std::string path = freshPath("newer");
  {
    auto s = StudyStore::open(path);
    ASSERT_TRUE(s);
    ASSERT_TRUE(s->database().exec("UPDATE schema_version SET version = 99"));
  }
  auto s = StudyStore::open(path);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("newer"), std::string::npos);
}

TEST(StudyStore, ParticipantIdsAreStoredVerbatimAndNeverReused) {
  // Nasty IDs round-trip byte for byte; a second session of any of them is refused.
  auto s = StudyStore::open(freshPath("ids"));
  ASSERT_TRUE(s);
  const std::vector<std::string> ids{"O'Brien",       "a\"b\"",      "x; DROP TABLE trials;--",
                                     "../../etc/pwd", "C:\\temp\\p", "Zoë_名前_🙂",
                                     "  spaced  ",    "%s%n%d",      "p,1"};
  for (const auto& id : ids) {
    auto ses = s->startSession(newSession(id));
    ASSERT_TRUE(ses) << id << ": " << ses.error().str();
    ASSERT_TRUE(s->recordTrial(trial(ses->sessionId, 0), timing(3)));
  }
  for (const auto& id : ids) {
    auto again = s->startSession(newSession(id));
    ASSERT_FALSE(again) << id;
    EXPECT_EQ(again.error().code, ErrorCode::kBadInput);
    EXPECT_NE(again.error().message.find("--resume"), std::string::npos);
  }
  auto rows = s->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ((*rows)[i].participantId, ids[i]);
  EXPECT_EQ(s->database().queryText("SELECT count(*) FROM participants")->value(),
            std::to_string(ids.size()));
  EXPECT_EQ(s->integrityCheck().value(), "ok");
}

TEST(StudyStore, AbortedSessionStaysUnfinishedAndKeepsItsTrials) {
  // An aborted session is marked so but not finished (resumable); its trials stay; finishing
  // it later stores UTF-8 comments byte for byte.
  auto s = StudyStore::open(freshPath("aborted"));
  ASSERT_TRUE(s);
  auto ses = s->startSession(newSession("a1"));
  ASSERT_TRUE(ses);
  ASSERT_TRUE(s->recordTrial(trial(ses->sessionId, 0), timing(3)));
  ASSERT_TRUE(s->markAborted(ses->sessionId));
  auto found = s->findSession("a1").value().value();
  EXPECT_TRUE(found.abortedAt.has_value());
  EXPECT_FALSE(found.finishedAt.has_value());
  EXPECT_EQ(s->completedTrials(ses->sessionId).value(), std::vector<int>{0});
  const std::string comment = "motion was \"dizzying\" — 深さ";
  ASSERT_TRUE(s->finishSession(ses->sessionId, comment));
  EXPECT_EQ(s->feedback(ses->sessionId).value().value(), comment);
  EXPECT_TRUE(s->findSession("a1").value().value().finishedAt.has_value());
}

TEST(StudyStore, ParticipantNumbersFollowEnrolment) {
  // Numbers (the Latin-square row) are 1, 2, 3 in enrolment order and reach the plan.
  auto s = StudyStore::open(freshPath("numbers"));
  ASSERT_TRUE(s);
  for (int i = 1; i <= 3; ++i) {
    auto ses = s->startSession(newSession(strf("p%d", i)));
    ASSERT_TRUE(ses);
    EXPECT_EQ(ses->participantNumber, i);
    EXPECT_EQ(ses->plan, strf("{\"participant_number\":%d}", i));
  }
}

TEST(StudyStore, RecordedTrialReadsBackAsTheSameRecord) {
  // What recordTrial stores comes back from the trial_results view field for field, with the
  // participant, source and completion time filled in by the database.
  auto s = StudyStore::open(freshPath("roundtrip"));
  ASSERT_TRUE(s);
  auto ses = s->startSession(newSession("rt"));
  ASSERT_TRUE(ses);
  TrialRecord in = trial(ses->sessionId, 1);
  in.isPractice = true;
  in.timedOut = true;
  ASSERT_TRUE(s->recordTrial(in, timing(2)));
  auto rows = s->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 1u);
  const TrialRecord& out = (*rows)[0];
  EXPECT_EQ(out.participantId, "rt");
  EXPECT_EQ(out.sessionId, in.sessionId);
  EXPECT_EQ(out.trialIndex, 1);
  EXPECT_EQ(out.system, "xray");
  EXPECT_EQ(out.cue, "stereo");
  EXPECT_TRUE(out.isPractice);
  EXPECT_EQ(out.dataset, "head");
  EXPECT_EQ(out.feature, "bead1");
  EXPECT_EQ(out.target, in.target);
  EXPECT_EQ(out.placed, in.placed);
  EXPECT_EQ(out.distance, in.distance);
  EXPECT_EQ(out.timeS, in.timeS);
  EXPECT_TRUE(out.timedOut);
  EXPECT_EQ(out.source, "scripted");
  EXPECT_FALSE(out.completedAt.empty());
}

TEST(StudyStore, DuplicateTrialIsRefused) {
  // The same trial cannot be stored twice (a resumed session never duplicates one).
  auto s = StudyStore::open(freshPath("dup"));
  ASSERT_TRUE(s);
  auto ses = s->startSession(newSession("p"));
  ASSERT_TRUE(ses);
  ASSERT_TRUE(s->recordTrial(trial(ses->sessionId, 0), timing(2)));
  auto again = s->recordTrial(trial(ses->sessionId, 0), timing(2));
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::kDatabase);
  EXPECT_EQ(s->completedTrials(ses->sessionId).value(), std::vector<int>{0});
  // Nor can a trial name a session that does not exist (foreign keys are on).
  EXPECT_FALSE(s->recordTrial(trial(12345, 0), timing(2)));
}

TEST(StudyStore, FullDiskFailsCleanlyAndKeepsCommittedTrials) {
  // When the file cannot grow, recordTrial fails with SQLITE_FULL and earlier trials remain.
  const std::string path = freshPath("full");
  std::int64_t session = 0;
  {
    auto s = StudyStore::open(path);
    ASSERT_TRUE(s);
    session = s->startSession(newSession("p"))->sessionId;
  }
  StoreOptions o;
  auto pages = StudyStore::open(path)->database().queryText("PRAGMA page_count");
  o.maxPageCount = std::stoll(pages->value()) + 6;
  auto s = StudyStore::open(path, o);
  ASSERT_TRUE(s) << s.error().str();
  int stored = 0;
  Result<void> r;
  for (int i = 0; i < 200 && (r = s->recordTrial(trial(session, i), timing(2000))); ++i) ++stored;
  ASSERT_FALSE(r) << "the capped database never filled";
  EXPECT_GT(stored, 0);
  EXPECT_NE(r.error().message.find("full"), std::string::npos) << r.error().str();
  EXPECT_NE(r.error().message.find(std::to_string(SQLITE_FULL)), std::string::npos);
  auto done = s->completedTrials(session);
  ASSERT_TRUE(done);
  EXPECT_EQ(static_cast<int>(done->size()), stored);
  EXPECT_EQ(s->integrityCheck().value(), "ok");
}

TEST(StudyStore, ReadOnlyStoreReadsButNeverWrites) {
  // Analysis opens read-only: it reads the view, and every write fails as read-only.
  const std::string path = freshPath("ro");
  {
    auto s = StudyStore::open(path);
    ASSERT_TRUE(s);
    auto ses = s->startSession(newSession("p"));
    ASSERT_TRUE(s->recordTrial(trial(ses->sessionId, 0), timing(1)));
  }
  StoreOptions o;
  o.readOnly = true;
  auto s = StudyStore::open(path, o);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->trialResults()->size(), 1u);
  auto w = s->startSession(newSession("q"));
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("readonly"), std::string::npos) << w.error().str();
  EXPECT_FALSE(StudyStore::open(freshPath("ro_missing"), o));
}

TEST(StudyStore, FeedbackIsStoredWithTheSession) {
  // End-of-session comments are kept verbatim and the session is marked finished.
  auto s = StudyStore::open(freshPath("feedback"));
  ASSERT_TRUE(s);
  auto ses = s->startSession(newSession("p"));
  ASSERT_TRUE(ses);
  ASSERT_TRUE(s->finishSession(ses->sessionId, "motion made me dizzy; \"stereo\" was fine"));
  EXPECT_EQ(s->feedback(ses->sessionId).value().value(),
            "motion made me dizzy; \"stereo\" was fine");
  EXPECT_TRUE(s->findSession("p").value()->finishedAt.has_value());
}

}  // namespace
}  // namespace dc::study
