// study merge: one protocol by hash, (station, participant) as the key, nothing lost or
// duplicated, idempotent, atomic, and bad inputs refused before anything is written.
#include "study/data/study_merge.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <gtest/gtest.h>

#include "study/data/protocol.h"
#include "study/data/study_schema.h"
#include "study/data/study_store.h"

namespace dc::study {
namespace {

namespace fs = std::filesystem;

class StudyMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("depthcue_merge_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // A station's database: one session per ID with `trials` trials each.
  std::string station(const std::string& name, const std::vector<std::string>& ids,
                      const std::string& stationName = "", int trials = 3,
                      const std::string& protocol = R"({"name":"quick"})") const {
    const std::string path = file(name);
    auto s = StudyStore::open(path);
    EXPECT_TRUE(s) << s.error().str();
    for (const std::string& id : ids) {
      NewSession n{id,       "scripted",  "quick",
                   "digest", protocol,    "simulated:seed=1",
                   {},       stationName, protocolHash(protocol)};
      n.makePlan = [](int) -> Result<std::string> { return std::string("{}"); };
      auto ses = s->startSession(n);
      EXPECT_TRUE(ses) << ses.error().str();
      for (int i = 0; i < trials; ++i) {
        TrialRecord t;
        t.sessionId = ses->sessionId;
        t.trialIndex = i;
        t.system = "xray";
        t.cue = i % 2 ? "motion" : "stereo";
        t.dataset = "head";
        t.feature = "bead" + std::to_string(i);
        t.distance = 0.01 * (i + 1);
        t.timeS = 2.0 + i;
        EXPECT_TRUE(s->recordTrial(t, FrameTiming{{16.7f, 16.7f}, 0, 60.0}));
      }
      EXPECT_TRUE(s->finishSession(ses->sessionId, "fine"));
    }
    return path;
  }

  static std::string bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }

  fs::path dir_;
};

TEST_F(StudyMerge, NamedStationsKeepCollidingIdsApartAndReMergeAddsNothing) {
  // Both stations have P1: refused unless named; named, every row arrives once, a second
  // merge adds nothing and leaves the file's bytes alone, and a new trial arrives alone.
  const std::string a = station("a.sqlite", {"P1", "P2"});
  const std::string b = station("b.sqlite", {"P1"});
  const std::string out = file("all.sqlite");
  auto refused = mergeStudies(std::vector<MergeInput>{{a, ""}, {b, ""}}, out);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().exitStatus(), 2);
  EXPECT_NE(refused.error().str().find("P1"), std::string::npos) << refused.error().str();
  EXPECT_NE(refused.error().str().find("a.sqlite"), std::string::npos);
  EXPECT_NE(refused.error().str().find("b.sqlite"), std::string::npos);
  EXPECT_NE(refused.error().str().find("--station"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));

  const std::vector<MergeInput> named{{a, "north"}, {b, "south"}};
  auto r = mergeStudies(named, out);
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_EQ(r->inputs[0], (MergeCounts{2, 6, 6, 2}));
  EXPECT_EQ(r->inputs[1], (MergeCounts{1, 3, 3, 1}));
  EXPECT_EQ(r->added, (MergeCounts{3, 9, 9, 3}));
  EXPECT_EQ(r->after, (MergeCounts{3, 9, 9, 3}));
  EXPECT_EQ(r->integrity, "ok");
  EXPECT_EQ(r->protocolHash, protocolHash(R"({"name":"quick"})"));
  EXPECT_TRUE(r->written);
  {
    StoreOptions ro;
    ro.readOnly = true;
    auto s = StudyStore::open(out, ro);
    ASSERT_TRUE(s) << s.error().str();
    auto rows = s->trialResults();
    ASSERT_TRUE(rows);
    std::map<std::string, int> perSubject;
    for (const TrialRecord& t : *rows) perSubject[t.station + "/" + t.participantId]++;
    EXPECT_EQ(perSubject,
              (std::map<std::string, int>{{"north/P1", 3}, {"north/P2", 3}, {"south/P1", 3}}));
  }
  const std::string before = bytes(out);
  auto again = mergeStudies(named, out);
  ASSERT_TRUE(again) << again.error().str();
  EXPECT_EQ(again->added, MergeCounts{});
  EXPECT_EQ(again->before, again->after);
  EXPECT_FALSE(again->written);
  EXPECT_EQ(bytes(out), before);

  // A trial recorded at station a since then is the only thing the next merge adds.
  {
    auto s = StudyStore::open(a);
    ASSERT_TRUE(s);
    TrialRecord t;
    t.sessionId = 1;
    t.trialIndex = 7;
    t.system = "volume";
    t.cue = "stereo";
    t.dataset = "head";
    t.feature = "late";
    ASSERT_TRUE(s->recordTrial(t, FrameTiming{}));
  }
  auto more = mergeStudies(named, out);
  ASSERT_TRUE(more) << more.error().str();
  EXPECT_EQ(more->added, (MergeCounts{0, 1, 1, 0}));
  EXPECT_EQ(more->after.trials, 10);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".merge-"), std::string::npos) << e.path();
}

TEST_F(StudyMerge, StationsNamedAtRunTimeNeedNoMergeOption) {
  // Sessions stored with their station merge without --station; the key is (station, ID).
  const std::string a = station("a.sqlite", {"P1"}, "north");
  const std::string b = station("b.sqlite", {"P1"}, "south");
  auto r = mergeStudies(std::vector<MergeInput>{{a, ""}, {b, ""}}, file("all.sqlite"));
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_EQ(r->after.sessions, 2);
  // Renaming a stored station is refused.
  auto renamed = mergeStudies(std::vector<MergeInput>{{a, "east"}}, file("x.sqlite"));
  ASSERT_FALSE(renamed);
  EXPECT_NE(renamed.error().str().find("north"), std::string::npos) << renamed.error().str();
}

TEST_F(StudyMerge, DifferentProtocolsAreRefusedWithBothHashes) {
  // Sessions of two protocols never mix: the error names both files and both hashes.
  const std::string a = station("a.sqlite", {"P1"}, "n");
  const std::string other = R"({"name":"quick","trials":{"per_condition":3}})";
  const std::string b = station("b.sqlite", {"P2"}, "s", 3, other);
  auto r = mergeStudies(std::vector<MergeInput>{{a, ""}, {b, ""}}, file("all.sqlite"));
  ASSERT_FALSE(r);
  const std::string e = r.error().str();
  EXPECT_EQ(r.error().exitStatus(), 2);
  EXPECT_NE(e.find("a.sqlite"), std::string::npos) << e;
  EXPECT_NE(e.find("b.sqlite"), std::string::npos) << e;
  EXPECT_NE(e.find(protocolHash(R"({"name":"quick"})")), std::string::npos) << e;
  EXPECT_NE(e.find(protocolHash(other)), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(file("all.sqlite")));
}

TEST_F(StudyMerge, FailedMergeLeavesTheOutputAsItWas) {
  // A merge refused half-way (a conflicting trial) leaves the earlier output byte for byte
  // and no temporary file.
  const std::string a = station("a.sqlite", {"P1"}, "n");
  const std::string out = file("all.sqlite");
  ASSERT_TRUE(mergeStudies(std::vector<MergeInput>{{a, ""}}, out));
  const std::string before = bytes(out);
  {
    auto s = StudyStore::open(a);
    ASSERT_TRUE(s);
    ASSERT_TRUE(
        s->database().exec("UPDATE trials SET completed_at = 'changed' WHERE "
                           "trial_index = 1"));
    TrialRecord t;
    t.sessionId = 1;
    t.trialIndex = 9;
    t.system = "xray";
    t.cue = "stereo";
    ASSERT_TRUE(s->recordTrial(t, FrameTiming{}));
  }
  auto r = mergeStudies(std::vector<MergeInput>{{a, ""}}, out);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find("differs"), std::string::npos) << r.error().str();
  EXPECT_EQ(bytes(out), before);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".merge-"), std::string::npos) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 2u);  // a.sqlite and all.sqlite
}

TEST_F(StudyMerge, BadInputsAreRefusedNamingTheFile) {
  // Missing, not a database, too old, output equal to an input, a name given twice, a bad
  // station name: one error each, exit status 2, naming the file or option; nothing written.
  const std::string a = station("a.sqlite", {"P1"}, "n");
  const std::string junk = file("junk.sqlite");
  std::ofstream(junk) << "not a database at all, just text that is long enough to read";
  const std::string old = file("old.sqlite");
  {
    auto d = db::Database::open(old, db::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(d->exec(studyMigrations()[i].sql));
    ASSERT_TRUE(d->exec("UPDATE schema_version SET version = 4"));
  }
  const std::string out = file("all.sqlite");
  struct Case {
    std::vector<MergeInput> inputs;
    std::string out, needle;
  };
  const std::vector<Case> cases{{{{file("missing.sqlite"), ""}}, out, "missing.sqlite"},
                                {{{junk, ""}}, out, "junk.sqlite"},
                                {{{old, ""}}, out, "schema version 4"},
                                {{{a, ""}}, a, "--out is also an input"},
                                {{{a, ""}, {a, ""}}, out, "given twice"},
                                {{{a, "no spaces"}}, out, "--station"},
                                {{{a, ""}}, file("nofolder/all.sqlite"), "does not exist"},
                                {{{a, ""}}, junk, "junk.sqlite"}};
  for (const Case& c : cases) {
    auto r = mergeStudies(c.inputs, c.out);
    ASSERT_FALSE(r) << c.needle;
    EXPECT_EQ(r.error().exitStatus(), 2) << r.error().str();
    EXPECT_NE(r.error().str().find(c.needle), std::string::npos) << r.error().str();
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace dc::study
