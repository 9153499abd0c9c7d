// Sessions: the plan follows the Latin square and the protocol's trial counts; a resume
// continues at the first unfinished trial of the same protocol and source, and only then.
#include "study/data/session.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include <gtest/gtest.h>

namespace dc::study {
namespace {

Protocol testProtocol(int perCondition = 3, int practice = 1) {
  // Built by concatenation: GCC 12's -Wrestrict misfires on std::string::replace here.
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "t",
    "datasets": [{"id": "d", "source": "phantom:head:8", "features": [
       {"id": "f1", "unit": [0.1, 0.1, 0.1]}, {"id": "f2", "unit": [0.5, 0.5, 0.5]},
       {"id": "f3", "unit": [0.9, 0.9, 0.9]}]}],
    "systems": [{"system": "xray", "dataset": "d"}, {"system": "volume", "dataset": "d"}],
    "cues": ["stereo", "motion", "stereo_motion"],
    "trials": {"per_condition": )" +
                           std::to_string(perCondition) + R"(, "practice_per_condition": )" +
                           std::to_string(practice) + "}}";
  auto p = parseProtocol(text, "t.json", ".");
  EXPECT_TRUE(p);
  return *p;
}

std::string freshSessionPath(const std::string& name) {
  const auto p = std::filesystem::path(::testing::TempDir()) /
                 ("dc_session_" + std::to_string(getpid()) + "_" + name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p.string();
}

TrialRecord resultFor(const ActiveSession& s, int index) {
  const auto& t = s.plan.trials[index];
  TrialRecord r;
  r.sessionId = s.info.sessionId;
  r.trialIndex = index;
  r.system = std::string(toString(t.system));
  r.cue = std::string(toString(t.cue));
  r.isPractice = t.isPractice;
  r.dataset = t.dataset;
  r.feature = t.feature;
  r.target = r.placed = t.targetUnit;
  return r;
}

TEST(SessionPlan, FollowsTheProtocolAndTheLatinSquare) {
  // 2 systems × 3 cues × (1 practice + 3) trials; cue order is the participant's square row;
  // each condition's features are all used once before any repeats.
  const Protocol p = testProtocol();
  std::set<std::vector<Cue>> orders;
  for (int n = 1; n <= 6; ++n) {
    auto plan = makeSessionPlan(p, n);
    ASSERT_TRUE(plan);
    ASSERT_EQ(plan->trials.size(), 24u);
    orders.insert(plan->cueOrder);
    for (std::size_t i = 0; i < plan->trials.size(); ++i) {
      const auto& t = plan->trials[i];
      EXPECT_EQ(t.index, static_cast<int>(i));
      EXPECT_EQ(t.isPractice, i % 4 == 0);
      EXPECT_EQ(t.cue, plan->cueOrder[(i / 4) % 3]);
      EXPECT_EQ(t.system, plan->systemOrder[i / 12]);
    }
    for (int c = 0; c < 6; ++c) {
      std::set<std::string> first3;
      for (int k = 0; k < 3; ++k) first3.insert(plan->trials[c * 4 + k].feature);
      EXPECT_EQ(first3.size(), 3u);
    }
    // Odd participants start with the first listed system, even ones with the second.
    EXPECT_EQ(plan->systemOrder[0], n % 2 ? StudySystem::kXray : StudySystem::kVolume);
  }
  EXPECT_EQ(orders.size(), 6u);
}

TEST(SessionPlan, RoundTripsThroughJson) {
  // The stored plan reads back identical.
  auto plan = makeSessionPlan(testProtocol(), 4);
  ASSERT_TRUE(plan);
  auto back = planFromJson(planToJson(*plan));
  ASSERT_TRUE(back);
  EXPECT_EQ(planToJson(*back), planToJson(*plan));
  EXPECT_FALSE(planFromJson("{\"trials\": 3}"));
}

TEST(Session, ResumeStartsAtTheFirstUnfinishedTrial) {
  // After trials 0, 1 and 3 are stored, a resume runs 2, 4, 5, ...; then it finishes.
  auto store = StudyStore::open(freshSessionPath("resume"));
  ASSERT_TRUE(store);
  const Protocol p = testProtocol();
  auto s = openSession(*store, p, {"p1", "scripted", "simulated:seed=1", false});
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ(s->remaining.size(), 24u);
  for (int i : {0, 1, 3}) ASSERT_TRUE(store->recordTrial(resultFor(*s, i), {}));
  auto again = openSession(*store, p, {"p1", "scripted", "simulated:seed=1", false});
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("--resume"), std::string::npos);
  auto r = openSession(*store, p, {"p1", "scripted", "simulated:seed=1", true});
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_TRUE(r->resumed);
  ASSERT_EQ(r->remaining.size(), 21u);
  EXPECT_EQ(r->remaining[0], 2);
  EXPECT_EQ(r->remaining[1], 4);
  EXPECT_EQ(planToJson(r->plan), planToJson(s->plan));
  ASSERT_TRUE(finishSession(*store, *r, "done"));
  auto after = openSession(*store, p, {"p1", "scripted", "simulated:seed=1", true});
  ASSERT_FALSE(after);
  EXPECT_NE(after.error().message.find("already complete"), std::string::npos);
}

TEST(Session, ResumeRefusesAnotherSourceOrProtocol) {
  // Human and scripted data never mix; a changed protocol cannot continue a session.
  auto store = StudyStore::open(freshSessionPath("mix"));
  ASSERT_TRUE(store);
  const Protocol p = testProtocol();
  ASSERT_TRUE(openSession(*store, p, {"p1", "human", "viewer", false}));
  auto asScript = openSession(*store, p, {"p1", "scripted", "script:x", true});
  ASSERT_FALSE(asScript);
  EXPECT_NE(asScript.error().message.find("never mixed"), std::string::npos);
  auto changed = openSession(*store, testProtocol(4), {"p1", "human", "viewer", true});
  ASSERT_FALSE(changed);
  EXPECT_NE(changed.error().message.find("not the protocol"), std::string::npos);
  auto nobody = openSession(*store, p, {"p2", "human", "viewer", true});
  ASSERT_FALSE(nobody);
  EXPECT_NE(nobody.error().message.find("no session to resume"), std::string::npos);
}

// In a forked child: 0 when it gets the session's lock, 2 when refused as in use, 1 else.
int lockInChild(const std::string& path, std::int64_t sessionId) {
  const pid_t pid = fork();
  if (pid == 0) {
    auto l = SessionLock::acquire(path, sessionId, "p1");
    _exit(l ? 0 : (l.error().message.find("another process") != std::string::npos ? 2 : 1));
  }
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(Session, OneProcessHoldsASession) {
  // While this process holds a session (openSession took its lock), another process cannot
  // take it, but can take another session; this process shares it; once released it is free.
  auto store = StudyStore::open(freshSessionPath("lock"));
  ASSERT_TRUE(store);
  const Protocol p = testProtocol();
  auto s = openSession(*store, p, {"p1", "scripted", "simulated:seed=1", false});
  ASSERT_TRUE(s) << s.error().str();
  ASSERT_TRUE(s->lock);
  EXPECT_EQ(lockInChild(store->path(), s->info.sessionId), 2);
  EXPECT_EQ(lockInChild(store->path(), s->info.sessionId + 1), 0);
  auto again = SessionLock::acquire(store->path(), s->info.sessionId, "p1");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->get(), s->lock.get());
  again->reset();
  s->lock.reset();
  EXPECT_EQ(lockInChild(store->path(), s->info.sessionId), 0);
}

TEST(Session, RejectsControlCharactersInIds) {
  // Empty IDs and IDs with control characters are refused before anything is written.
  EXPECT_FALSE(checkParticipantId(""));
  EXPECT_FALSE(checkParticipantId("a\nb"));
  EXPECT_FALSE(checkParticipantId("a\tb"));
  EXPECT_FALSE(checkParticipantId(std::string(300, 'x')));
  EXPECT_TRUE(checkParticipantId("O'Brien; \"x\" ../ü/\\"));
}

}  // namespace
}  // namespace dc::study
