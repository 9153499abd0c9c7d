// The protocols built into the executable load and run: a simulated participant completes a
// session of each, every planned trial stored; and each runs the same study as the shipped file
// it is built from (same plans, and its sessions resume with that file).
#include "study/run/builtin_protocol.h"

#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include <gtest/gtest.h>

#include "study/data/protocol.h"
#include "study/data/session.h"
#include "study/data/session_plan.h"
#include "study/data/simulated_observer.h"
#include "study/data/study_store.h"
#include "study/run/dataset_features.h"
#include "study/run/headless_presenter.h"
#include "study/run/trial_runner.h"

namespace dc::study {
namespace {

std::string shipped(const std::string& name) {
  std::ifstream f(std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/" + name, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Protocol resolved(std::string_view text, const std::string& name) {
  auto p = parseProtocol(text, name, ".");
  if (!p) {
    for (const Error& e : p.error()) ADD_FAILURE() << e.str();
    return {};
  }
  auto features = resolvePhantomFeatures(*p);
  EXPECT_TRUE(features) << features.error().str();
  return *p;
}

// Runs one simulated participant through the protocol into a fresh in-memory database and
// returns the stored trials.
std::vector<TrialRecord> simulatedSession(const Protocol& protocol, SessionPlan& plan) {
  auto store = StudyStore::open(":memory:");
  EXPECT_TRUE(store) << store.error().str();
  if (!store) return {};
  SimulatedObserver observer(3);
  HeadlessPresenter presenter(observer, HeadlessOptions{});
  auto session =
      openSession(*store, protocol, {"sim-1", presenter.source(), presenter.observer(), false});
  EXPECT_TRUE(session) << session.error().str();
  if (!session) return {};
  plan = session->plan;
  auto sum = runSession(*store, *session, protocol, presenter);
  EXPECT_TRUE(sum) << sum.error().str();
  if (!sum) return {};
  EXPECT_EQ(sum->trialsRun, static_cast<int>(plan.trials.size()));
  EXPECT_TRUE(store->findSession("sim-1").value().value().finishedAt.has_value());
  return store->trialResults().value_or(std::vector<TrialRecord>{});
}

// Every planned trial is stored once, in order, as planned, with a finite placement and time.
void expectStoredAsPlanned(const std::vector<TrialRecord>& rows, const SessionPlan& plan) {
  ASSERT_EQ(rows.size(), plan.trials.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrialRecord& r = rows[i];
    const PlannedTrial& t = plan.trials[i];
    EXPECT_EQ(r.trialIndex, t.index);
    EXPECT_EQ(r.system, toString(t.system)) << i;
    EXPECT_EQ(r.cue, toString(t.cue)) << i;
    EXPECT_EQ(r.isPractice, t.isPractice) << i;
    EXPECT_EQ(r.target, t.targetUnit) << i;
    EXPECT_EQ(r.source, "scripted");
    EXPECT_GT(r.timeS, 0.0) << i;
    EXPECT_NEAR(r.distance, unitCubeDistance(r.target, r.placed), 1e-12) << i;
  }
}

// Trials per system, cue and kind (practice or not) of a plan.
std::map<std::string, int> conditionCounts(const SessionPlan& plan) {
  std::map<std::string, int> n;
  for (const PlannedTrial& t : plan.trials)
    ++n[std::string(toString(t.system)) + " " + std::string(toString(t.cue)) +
        (t.isPractice ? " practice" : "")];
  return n;
}

bool samePlan(const SessionPlan& a, const SessionPlan& b) {
  if (a.systemOrder != b.systemOrder || a.cueOrder != b.cueOrder) return false;
  if (a.trials.size() != b.trials.size()) return false;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const PlannedTrial &x = a.trials[i], &y = b.trials[i];
    if (x.system != y.system || x.cue != y.cue || x.isPractice != y.isPractice ||
        x.feature != y.feature || x.targetUnit != y.targetUnit)
      return false;
  }
  return true;
}

TEST(BuiltinProtocol, ReplicationRunsASimulatedSession) {
  // The built-in replication protocol runs: 2 systems × 3 cues × (6 trials + 1 practice), all
  // stored as planned.
  const Protocol p = resolved(builtinReplicationProtocol(), "builtin");
  SessionPlan plan;
  const auto rows = simulatedSession(p, plan);
  expectStoredAsPlanned(rows, plan);
  const auto n = conditionCounts(plan);
  EXPECT_EQ(n.size(), 12u);
  for (const auto& [condition, count] : n)
    EXPECT_EQ(count, condition.ends_with("practice") ? 1 : 6) << condition;
}

TEST(BuiltinProtocol, DemoRunsASimulatedSession) {
  // The built-in demo protocol runs: 2 systems × 3 cues × 2 trials, no practice, all stored.
  const Protocol p = resolved(builtinDemoProtocol(), "builtin demo");
  SessionPlan plan;
  const auto rows = simulatedSession(p, plan);
  expectStoredAsPlanned(rows, plan);
  const auto n = conditionCounts(plan);
  EXPECT_EQ(n.size(), 6u);
  for (const auto& [condition, count] : n) EXPECT_EQ(count, 2) << condition;
}

TEST(BuiltinProtocol, RunsTheSameStudiesAsTheShippedFiles) {
  // Each built-in protocol plans, for the first participants, the sessions its shipped file
  // plans, and a session it started resumes with the shipped file (the copy the demo writes).
  const std::pair<std::string_view, const char*> pairs[] = {
      {builtinReplicationProtocol(), "replication.json"}, {builtinDemoProtocol(), "demo.json"}};
  for (const auto& [builtin, file] : pairs) {
    const Protocol a = resolved(builtin, "builtin");
    const Protocol b = resolved(shipped(file), file);
    for (int participant = 1; participant <= 4; ++participant) {
      auto pa = makeSessionPlan(a, participant);
      auto pb = makeSessionPlan(b, participant);
      ASSERT_TRUE(pa && pb) << file;
      EXPECT_TRUE(samePlan(*pa, *pb)) << file << " participant " << participant;
    }
    auto store = StudyStore::open(":memory:");
    ASSERT_TRUE(store) << store.error().str();
    auto started = openSession(*store, a, {"p1", "scripted", "test", false});
    ASSERT_TRUE(started) << started.error().str();
    auto resumed = openSession(*store, b, {"p1", "scripted", "test", true});
    ASSERT_TRUE(resumed) << file << ": " << resumed.error().str();
    EXPECT_EQ(resumed->remaining.size(), started->plan.trials.size()) << file;
  }
}

}  // namespace
}  // namespace dc::study
