// The trial runner: the clock starts at the first presented frame, frame timing and dropped
// frames are recorded, each trial is committed before the next is shown, and a storage
// failure (full disk, read-only database) stops the session before another trial is shown.
#include "study/run/trial_runner.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "study/data/simulated_observer.h"
#include "study/run/headless_presenter.h"

namespace dc::study {
namespace {

using clock = std::chrono::steady_clock;

Protocol testProtocol(int perCondition) {
  // Built by concatenation: GCC 12's -Wrestrict misfires on std::string::replace here.
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "t",
    "datasets": [{"id": "d", "source": "phantom:head:8", "features": [
       {"id": "f1", "unit": [0.1, 0.2, 0.3]}, {"id": "f2", "unit": [0.7, 0.6, 0.5]}]}],
    "systems": [{"system": "xray", "dataset": "d"}, {"system": "volume", "dataset": "d"}],
    "cues": ["stereo", "motion", "stereo_motion"], "display": {"refresh_hz": 100},
    "trials": {"per_condition": )" +
                           std::to_string(perCondition) +
                           R"(, "practice_per_condition": 0, "time_limit_s": 2}})";
  auto p = parseProtocol(text, "t.json", ".");
  EXPECT_TRUE(p);
  return *p;
}

std::string freshPath(const std::string& name) {
  const auto p = std::filesystem::path(::testing::TempDir()) /
                 ("dc_runner_" + std::to_string(getpid()) + "_" + name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p.string();
}

// Frames at given times (seconds, from an arbitrary origin); actions at given frames.
class FakePresenter final : public StimulusPresenter {
 public:
  std::vector<double> frameTimes;
  std::vector<std::pair<std::size_t, CursorAction>> actions;  // delivered after frame i
  std::vector<std::array<double, 3>> cursorsShown;
  std::size_t frame = 0;
  double step = 0.01;  // seconds between frames after frameTimes

  std::string source() const override { return "scripted"; }
  std::string observer() const override { return "fake"; }
  double refreshHz() const override { return 100.0; }
  Result<void> beginTrial(const TrialStimulus&) override {
    frame = 0;
    return {};
  }
  Result<clock::time_point> presentFrame(const std::array<double, 3>& c) override {
    cursorsShown.push_back(c);
    const double t =
        frame < frameTimes.size()
            ? frameTimes[frame]
            : frameTimes.back() + step * static_cast<double>(frame - frameTimes.size() + 1);
    ++frame;
    return origin + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(t));
  }
  std::vector<CursorAction> pollInput() override {
    std::vector<CursorAction> out;
    for (const auto& [i, a] : actions) {
      if (i + 1 == frame) out.push_back(a);
    }
    return out;
  }
  void endTrial() override {}
  std::string collectFeedback(const std::string&) override { return "fb"; }

 private:
  clock::time_point origin = clock::now();
};

TEST(TrialRunner, ClockStartsAtTheFirstFrameAndCountsDroppedFrames) {
  // Time runs from the first shown frame (not from beginTrial) to the confirming frame; an
  // interval of 3 refresh periods drops 2 frames.
  const Protocol p = testProtocol(1);
  PlannedTrial t{0, StudySystem::kXray, Cue::kStereo, false, "d", "f1", {0.1, 0.2, 0.3}};
  FakePresenter fp;
  fp.frameTimes = {5.00, 5.01, 5.02, 5.05, 5.06};
  fp.actions = {{1, {CursorAction::Kind::kMoveTo, {0.2, 0.2, 0.3}, 0}},
                {2, {CursorAction::Kind::kMoveBy, {0.0, 0.0, 5.0}, 0}},
                {4, {CursorAction::Kind::kConfirm, {}, 0}}};
  TrialStimulus stim{p, p.systems[0], p.datasets[0], t, {0.5, 0.5, 0.5}, 1, 1};
  auto out = runTrial(fp, stim, 10.0);
  ASSERT_TRUE(out) << out.error().str();
  EXPECT_NEAR(out->timeS, 0.06, 1e-6);
  EXPECT_FALSE(out->timedOut);
  EXPECT_EQ(out->timing.intervalsMs.size(), 4u);
  EXPECT_NEAR(out->timing.intervalsMs[2], 30.0, 1e-3);
  EXPECT_EQ(out->timing.droppedFrames, 2);
  // The cursor never leaves the unit cube (the nudge of +5 in z is clamped).
  EXPECT_EQ(out->placedUnit, (std::array<double, 3>{0.2, 0.2, 1.0}));
  EXPECT_EQ(fp.cursorsShown[0], (std::array<double, 3>{0.5, 0.5, 0.5}));
  EXPECT_NEAR(unitCubeDistance(out->placedUnit, t.targetUnit), 0.7071067811865476, 1e-12);
}

TEST(TrialRunner, TimeLimitEndsTheTrialWhereTheCursorIs) {
  // With no confirm, the trial ends at the limit, marked timed out.
  const Protocol p = testProtocol(1);
  PlannedTrial t{0, StudySystem::kVolume, Cue::kMotion, false, "d", "f1", {0.1, 0.2, 0.3}};
  FakePresenter fp;
  fp.frameTimes = {0.0};
  fp.actions = {{3, {CursorAction::Kind::kMoveTo, {0.3, 0.3, 0.3}, 0}}};
  TrialStimulus stim{p, p.systems[1], p.datasets[0], t, {0.5, 0.5, 0.5}, 1, 1};
  auto out = runTrial(fp, stim, 1.0);
  ASSERT_TRUE(out);
  EXPECT_TRUE(out->timedOut);
  EXPECT_GE(out->timeS, 1.0);
  EXPECT_LT(out->timeS, 1.02);
  EXPECT_EQ(out->placedUnit, (std::array<double, 3>{0.3, 0.3, 0.3}));
}

// A presenter without vsync (here 100 kHz against a 100 Hz profile) times the trial out as
// usual; one whose clock stands still is an error, never a hang.
TEST(TrialRunner, UnsyncedPresentationTimesOutAndAFrozenClockIsAnError) {
  const Protocol p = testProtocol(1);
  PlannedTrial t{0, StudySystem::kVolume, Cue::kMotion, false, "d", "f1", {0.1, 0.2, 0.3}};
  TrialStimulus stim{p, p.systems[1], p.datasets[0], t, {0.5, 0.5, 0.5}, 1, 1};
  FakePresenter fast;
  fast.frameTimes = {0.0};
  fast.step = 1e-5;
  auto out = runTrial(fast, stim, 2.0);
  ASSERT_TRUE(out) << out.error().str();
  EXPECT_TRUE(out->timedOut);
  EXPECT_GE(out->timeS, 2.0);
  EXPECT_GT(fast.frame, 190000u);
  FakePresenter frozen;
  frozen.frameTimes = {0.0};
  frozen.step = 0.0;
  auto stuck = runTrial(frozen, stim, 2.0);
  ASSERT_FALSE(stuck);
  EXPECT_NE(stuck.error().str().find("clock does not advance"), std::string::npos);
  EXPECT_LT(frozen.frame, 200000u);
}

TEST(TrialRunner, ConfirmWithTheFirstFrameCountsAtTheNext) {
  // A confirm polled with the first frame is never accepted there: the trial ends at the
  // second frame, so no stored time is 0.
  const Protocol p = testProtocol(1);
  PlannedTrial t{0, StudySystem::kXray, Cue::kStereo, false, "d", "f1", {0.1, 0.2, 0.3}};
  FakePresenter fp;
  fp.frameTimes = {1.00, 1.02, 1.04};
  fp.actions = {{0, {CursorAction::Kind::kConfirm, {}, 0}}};
  TrialStimulus stim{p, p.systems[0], p.datasets[0], t, {0.5, 0.5, 0.5}, 1, 1};
  auto out = runTrial(fp, stim, 10.0);
  ASSERT_TRUE(out) << out.error().str();
  EXPECT_FALSE(out->timedOut);
  EXPECT_NEAR(out->timeS, 0.02, 1e-6);
}

TEST(TrialRunner, BlocksAreRunsOfOneSystemAndCue) {
  // Consecutive trials of one system and cue form a block; blocks are numbered in order.
  SessionPlan plan;
  const auto X = StudySystem::kXray, V = StudySystem::kVolume;
  const auto S = Cue::kStereo, M = Cue::kMotion;
  for (auto [sys, cue] : {std::pair{X, S}, {X, S}, {X, M}, {V, M}, {V, M}})
    plan.trials.push_back({0, sys, cue, false, "d", "f", {}});
  const auto b = blocksOf(plan);
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(b[0].number, 1);
  EXPECT_EQ(b[1].number, 1);
  EXPECT_EQ(b[2].number, 2);
  EXPECT_EQ(b[3].number, 3);
  EXPECT_EQ(b[4].number, 3);
  for (const BlockInfo& i : b) EXPECT_EQ(i.count, 3);
  EXPECT_EQ(b[3].system, V);
  EXPECT_TRUE(blocksOf(SessionPlan{}).empty());
}

TEST(TrialRunner, DroppedFrameEdges) {
  // Zero, negative and NaN intervals drop nothing; 1.49 periods none; 1.5 one; huge is capped.
  EXPECT_EQ(droppedFrames(0.0, 60), 0);
  EXPECT_EQ(droppedFrames(-1.0, 60), 0);
  EXPECT_EQ(droppedFrames(std::nan(""), 60), 0);
  EXPECT_EQ(droppedFrames(1.0 / 60, 0.0), 0);
  EXPECT_EQ(droppedFrames(1.49 / 60, 60), 0);
  EXPECT_EQ(droppedFrames(1.5 / 60, 60), 1);
  EXPECT_EQ(droppedFrames(1e300, 60), 999999);
}

// Wraps a presenter and checks, whenever a trial is about to be shown, that every earlier
// trial is already committed; runs a hook then (to break the database mid-session).
class SpyPresenter final : public StimulusPresenter {
 public:
  SpyPresenter(StimulusPresenter& inner, StudyStore& store, std::int64_t session)
      : inner_(inner), store_(store), session_(session) {}
  int shown = 0;
  std::function<void(int)> beforeTrial;

  std::string source() const override { return inner_.source(); }
  std::string observer() const override { return inner_.observer(); }
  double refreshHz() const override { return inner_.refreshHz(); }
  Result<void> beginTrial(const TrialStimulus& s) override {
    if (beforeTrial) beforeTrial(shown);
    // A second connection sees exactly the trials committed so far.
    auto other = StudyStore::open(store_.path());
    EXPECT_TRUE(other);
    EXPECT_EQ(static_cast<int>(other->completedTrials(session_)->size()), shown);
    ++shown;
    return inner_.beginTrial(s);
  }
  Result<clock::time_point> presentFrame(const std::array<double, 3>& c) override {
    return inner_.presentFrame(c);
  }
  std::vector<CursorAction> pollInput() override { return inner_.pollInput(); }
  void endTrial() override { inner_.endTrial(); }
  std::string collectFeedback(const std::string& p) override { return inner_.collectFeedback(p); }

 private:
  StimulusPresenter& inner_;
  StudyStore& store_;
  std::int64_t session_;
};

struct Rig {
  Protocol protocol = testProtocol(2);
  SimulatedObserver observer{11};
  HeadlessPresenter headless{observer, HeadlessOptions{100.0, 0.05, 3, 0, ""}};
};

TEST(TrialRunner, EachTrialIsCommittedBeforeTheNextIsShown) {
  // All 12 trials are stored, each visible to another connection before the next begins.
  Rig rig;
  auto store = StudyStore::open(freshPath("commit"));
  ASSERT_TRUE(store);
  auto s = openSession(*store, rig.protocol, {"p", "scripted", rig.observer.describe(), false});
  ASSERT_TRUE(s);
  SpyPresenter spy(rig.headless, *store, s->info.sessionId);
  int callbacks = 0;
  RunOptions ro;
  ro.committed = [&](const TrialProgress& p) {
    ++callbacks;
    EXPECT_EQ(p.done, callbacks);
  };
  auto sum = runSession(*store, *s, rig.protocol, spy, ro);
  ASSERT_TRUE(sum) << sum.error().str();
  EXPECT_EQ(sum->trialsRun, 12);
  EXPECT_EQ(callbacks, 12);
  EXPECT_EQ(spy.shown, 12);
  auto rows = store->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 12u);
  for (const auto& r : *rows) {
    EXPECT_NEAR(r.distance, unitCubeDistance(r.target, r.placed), 1e-12);
    EXPECT_GT(r.timeS, 1.0);  // the time limit (2 s) cuts the simulated ~60 s answers
    EXPECT_EQ(r.source, "scripted");
  }
  EXPECT_EQ(store->feedback(s->info.sessionId).value().value(), rig.observer.feedback());
  auto dropped = store->database().queryText("SELECT sum(dropped_frames) FROM frame_timing");
  EXPECT_NE(dropped->value_or("0"), "0");  // stalls of the headless clock were counted
}

TEST(TrialRunner, FullDiskStopsBeforeTheNextTrialIsShown) {
  // The trial that cannot be stored ends the session with SQLITE_FULL; nothing more is
  // shown and every earlier trial is intact.
  Rig rig;
  auto store = StudyStore::open(freshPath("full"));
  ASSERT_TRUE(store);
  auto s = openSession(*store, rig.protocol, {"p", "scripted", rig.observer.describe(), false});
  ASSERT_TRUE(s) << s.error().str();
  // Room for a few trials only: the file may grow by two pages. VACUUM first: a new file's
  // migrations rebuild tables and leave free pages inside it that trials could fill.
  ASSERT_TRUE(store->database().exec("VACUUM"));
  const auto pages = std::stoll(store->database().queryText("PRAGMA page_count")->value());
  ASSERT_TRUE(store->database().exec("PRAGMA max_page_count = " + std::to_string(pages + 2)));
  SpyPresenter spy(rig.headless, *store, s->info.sessionId);
  auto sum = runSession(*store, *s, rig.protocol, spy);
  ASSERT_FALSE(sum);
  EXPECT_NE(sum.error().message.find("was not saved, session stopped"), std::string::npos);
  EXPECT_NE(sum.error().message.find("full"), std::string::npos) << sum.error().str();
  const int stored = static_cast<int>(store->completedTrials(s->info.sessionId)->size());
  EXPECT_GT(stored, 0);
  EXPECT_LT(stored, 12);
  EXPECT_EQ(spy.shown, stored + 1);
  EXPECT_EQ(store->integrityCheck().value(), "ok");
}

TEST(TrialRunner, ReadOnlyDatabaseStopsBeforeTheNextTrialIsShown) {
  // A database that turns read-only mid-session stops it at the trial that cannot be saved.
  Rig rig;
  auto store = StudyStore::open(freshPath("readonly"));
  ASSERT_TRUE(store);
  auto s = openSession(*store, rig.protocol, {"p", "scripted", rig.observer.describe(), false});
  ASSERT_TRUE(s);
  SpyPresenter spy(rig.headless, *store, s->info.sessionId);
  spy.beforeTrial = [&](int shown) {
    if (shown == 3) {
      ASSERT_TRUE(store->database().exec("PRAGMA query_only = ON"));
    }
  };
  auto sum = runSession(*store, *s, rig.protocol, spy);
  ASSERT_FALSE(sum);
  EXPECT_NE(sum.error().message.find("trial 4 of 12 was not saved"), std::string::npos)
      << sum.error().str();
  EXPECT_NE(sum.error().message.find("readonly"), std::string::npos) << sum.error().str();
  EXPECT_EQ(spy.shown, 4);
  EXPECT_EQ(store->completedTrials(s->info.sessionId)->size(), 3u);
}

}  // namespace
}  // namespace dc::study
