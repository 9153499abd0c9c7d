// A human session end to end in the study window: `depthcue study run` with the viewer
// presenter in a real GLFW window under Xvfb, the participant's mouse and keys arriving as X
// events (xdotool, tests/window_session.sh), both systems and two cues, the trials committed
// with source 'human', their timing and frame intervals, and the typed feedback.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/data/study_store.h"
#include "tests/run_command.h"
#include "volume/base/format.h"

namespace dc {
using namespace dc::study;
namespace {

namespace fs = std::filesystem;

const std::string kExe = DEPTHCUE_EXE;
const std::string kDriver = std::string(DEPTHCUE_SOURCE_DIR) + "/tests/window_session.sh";

bool haveWindowTools() {
  return std::system("command -v xvfb-run >/dev/null 2>&1 && command -v xdotool >/dev/null 2>&1") ==
         0;
}

TEST(StudyWindow, HumanSessionInTheViewerWindow) {
  if (!haveWindowTools()) GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_study_window_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "p.json") << R"({
  "format": "depthcue-protocol", "version": 1, "name": "window-test",
  "datasets": [ { "id": "head", "source": "phantom:head:48", "features": "phantom" } ],
  "systems": [
    { "system": "xray", "dataset": "head", "settings": { "stereo_angle_deg": "auto", "motion_frames": 4, "window": [0.0, 0.8] } },
    { "system": "volume", "dataset": "head", "settings": { "image_size": 128, "motion_period_s": 2.0 } }
  ],
  "cues": ["stereo", "motion"],
  "trials": { "per_condition": 1, "practice_per_condition": 0, "time_limit_s": 30 },
  "counterbalancing": { "cue_order": "latin_square", "system_order": "alternate", "seed": 1 }
})";
  // Typed into the window's text box as X key events (xdotool under Xvfb sends no non-ASCII
  // characters to GLFW here, so the comment is ASCII; UTF-8 storage is tested in study/data).
  const std::string comment = "stereo helped; motion was \"dizzying\" (50% of the time)";
  std::ofstream(dir / "feedback.txt") << comment << "\n";
  const std::string db = (dir / "s.sqlite").string();
  auto r = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' " + kDriver + " 4 " +
                      (dir / "feedback.txt").string() + " -- " + kExe + " study run " +
                      (dir / "p.json").string() + " --participant 'p-01' --db " + db);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("session complete: 4 trials run now"), std::string::npos) << r.out;
  // The driver clicked and pressed Return while the window said "preparing": none of it may
  // become an answer (each answer comes a second after its trial's first frame, below).
  EXPECT_EQ(r.err.find("window_session: 0 inputs while preparing"), std::string::npos) << r.err;

  auto store = StudyStore::open(db);
  ASSERT_TRUE(store) << store.error().str();
  auto rows = store->trialResults();
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 4u);
  int xray = 0, volume = 0;
  for (const TrialRecord& t : *rows) {
    EXPECT_EQ(t.source, "human");
    EXPECT_EQ(t.participantId, "p-01");
    (t.system == "xray" ? xray : volume)++;
    // The driver waits a second after the trial's window appears before it acts: an answer
    // from input before the first frame would be near 0.
    EXPECT_GT(t.timeS, 0.9) << t.system << " " << t.cue;
    // The mouse moved the cursor away from the start (0.5, 0.5, 0.5) before the confirm.
    const double moved =
        std::abs(t.placed[0] - 0.5) + std::abs(t.placed[1] - 0.5) + std::abs(t.placed[2] - 0.5);
    EXPECT_GT(moved, 0.01) << t.system << " " << t.cue;
    for (double c : t.placed) {
      EXPECT_GE(c, 0.0);
      EXPECT_LE(c, 1.0);
    }
  }
  EXPECT_EQ(xray, 2);
  EXPECT_EQ(volume, 2);
  // The volume's stereo trial stores the eye separation its pair was made with and the
  // renderer; motion alone has no pair, and X-ray pairs are shown as they are.
  for (const TrialRecord& t : *rows) {
    const bool pair = t.system == "volume" && t.cue == "stereo";
    EXPECT_EQ(t.eyeSeparationMm.has_value(), pair) << t.system << " " << t.cue;
    if (pair && t.eyeSeparationMm) {
      // A 128 px image on a 520 mm, 1920 px screen is 35 mm wide: the budget's separation for
      // so shallow a scene is hyperstereo (metres), still a finite positive number.
      EXPECT_GT(*t.eyeSeparationMm, 1.0);
      EXPECT_LT(*t.eyeSeparationMm, 1e4);
    }
    EXPECT_EQ(t.renderer, t.system == "volume" ? "raycast" : "") << t.system;
  }
  // Every condition was made before the first trial: each trial's stimulus followed its turn
  // within a second (stored per trial).
  auto waits = store->database().queryText(
      "SELECT count(*) FROM trials WHERE stimulus_wait_s IS NOT NULL AND stimulus_wait_s < 1.0");
  ASSERT_TRUE(waits && *waits);
  EXPECT_EQ(**waits, "4");
  // Every trial ended on the participant's confirm, none at the time limit (the input arrived).
  auto answered =
      store->database().queryText("SELECT count(*) FROM trial_results WHERE timed_out = 0");
  ASSERT_TRUE(answered);
  EXPECT_EQ(answered->value_or(""), "4") << "a trial timed out: the input was lost";
  auto session = store->findSession("p-01").value().value();
  EXPECT_EQ(session.observer, "viewer");
  EXPECT_EQ(store->feedback(session.sessionId).value().value(), comment);
  // Each trial's frame intervals are recorded: at least the first stimulus frame and the one
  // the confirm arrived on, and together they span the trial's time.
  auto timing = store->database().prepare(
      "SELECT t.trial_index, f.frame_count, f.mean_interval_ms, t.time_s FROM frame_timing f "
      "JOIN trials t ON t.session_id = f.session_id AND t.trial_index = f.trial_index");
  ASSERT_TRUE(timing);
  int timed = 0;
  while (timing->step().value_or(false)) {
    ++timed;
    const std::int64_t frames = timing->getInt64(1);
    EXPECT_GE(frames, 2) << "trial " << timing->getInt64(0);
    const double spanMs = timing->getDouble(2) * static_cast<double>(frames - 1);
    EXPECT_NEAR(spanMs, timing->getDouble(3) * 1000.0, 1.0) << "trial " << timing->getInt64(0);
  }
  EXPECT_EQ(timed, 4);
  EXPECT_EQ(store->integrityCheck().value(), "ok");

  // A simulated participant in the same database: the export never pools the two sources.
  auto sim = runCommand(kExe + " study run " + (dir / "p.json").string() +
                        " --participant sim --simulated --quiet --db " + db);
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string out = (dir / "export").string();
  auto mixed = runCommand(kExe + " study export --db " + db + " --out " + out);
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("4 human and 4 scripted trials, never pooled"), std::string::npos)
      << mixed.err;
  auto human = runCommand(kExe + " study export --db " + db + " --out " + out + " --source human");
  ASSERT_EQ(human.status, 0) << human.err;
  EXPECT_NE(human.out.find("4 human trials"), std::string::npos) << human.out;
}

// A session over a real CT volume (../shared/data) with the default "reference" target cue:
// before each trial a mono reference view rings the named target, R brings it back in a trial,
// the trial's clock starts at its stimulus's first frame (the Enter leaving the reference is no
// answer), the stimulus follows its turn within a second, and the reference screen is saved.
TEST(StudyWindow, RealVolumeSessionWithReferenceCue) {
  if (!haveWindowTools()) GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const std::string ct = std::string(DEPTHCUE_SHARED_DIR) + "/data/volumes/CT_AVM.nii.gz";
  if (!fs::exists(ct)) GTEST_SKIP() << ct << " is not there";
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_study_window_ct_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "shots");
  // Two dense bright regions of the scan (found as the densest voxels above 200), named for
  // the participant; no dims: the file's are used.
  std::ofstream(dir / "p.json") << R"({
  "format": "depthcue-protocol", "version": 1, "name": "ct-reference",
  "datasets": [ { "id": "ct", "source": ")" +
                                       ct + R"(", "features": [
    { "id": "low", "name": "low bright cluster", "instruction": "the centre of the low bright cluster", "voxel": [67, 112, 10] },
    { "id": "side", "name": "side bright cluster", "instruction": "the centre of the side bright cluster", "voxel": [31, 85, 40] } ] } ],
  "systems": [
    { "system": "xray", "dataset": "ct", "settings": { "motion_frames": 4 } },
    { "system": "volume", "dataset": "ct", "settings": { "image_size": 128, "transfer_function": "bone" } }
  ],
  "cues": ["stereo"],
  "trials": { "per_condition": 2, "practice_per_condition": 0, "time_limit_s": 60 },
  "display": { "window": [900, 700] },
  "counterbalancing": { "cue_order": "latin_square", "system_order": "alternate", "seed": 3 }
})";
  std::ofstream(dir / "feedback.txt") << "the rings helped\n";
  const std::string db = (dir / "s.sqlite").string();
  auto r = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' env REF_AGAIN=2 " + kDriver + " 4 " +
                      (dir / "feedback.txt").string() + " -- " + kExe + " study run " +
                      (dir / "p.json").string() + " --participant ct-1 --db " + db +
                      " --screenshots " + (dir / "shots").string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  auto store = StudyStore::open(db);
  ASSERT_TRUE(store) << store.error().str();
  const auto rows = store->trialResults().value();
  ASSERT_EQ(rows.size(), 4u);
  for (const TrialRecord& t : rows) {
    EXPECT_EQ(t.targetCue, "reference");
    EXPECT_EQ(t.source, "human");
    EXPECT_FALSE(t.timedOut) << t.system;
    // The driver waits a second after the trial's stimulus appears: the Enter that left the
    // reference screen would give a time near 0.
    EXPECT_GT(t.timeS, 0.9) << t.system;
  }
  // Trial 2 looked at the reference again (R) for half a second: its clock kept running.
  auto second = store->database().queryText("SELECT time_s FROM trials WHERE trial_index = 1");
  ASSERT_TRUE(second && *second);
  EXPECT_GT(std::stod(**second), 1.9);
  // Every trial's stimulus was ready within a second of its turn (all prepared up front).
  auto waits = store->database().queryText(
      "SELECT count(*) FROM trials WHERE stimulus_wait_s IS NOT NULL AND stimulus_wait_s < 1.0");
  ASSERT_TRUE(waits && *waits);
  EXPECT_EQ(**waits, "4");
  EXPECT_TRUE(fs::exists(dir / "shots" / "reference.png"));
  EXPECT_TRUE(fs::exists(dir / "shots" / "trial-1.png"));
}

// A region-enhanced volume condition in the study window: the region follows the participant's
// cursor with live updates from a worker (as in `view`), the placing keys reach it (F detaches
// it, L moves it, logged), the keys are named on screen, and the trials are recorded with the
// technique and its parameters as before.
TEST(StudyWindow, RegionTechniqueFollowsTheCursorLiveAndTakesThePlacingKeys) {
  if (!haveWindowTools()) GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_study_window_live_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "p.json") << R"({
  "format": "depthcue-protocol", "version": 1, "name": "live-region-test",
  "datasets": [ { "id": "head", "source": "phantom:head:40", "features": "phantom" } ],
  "systems": [ { "system": "volume", "dataset": "head", "settings": { "image_size": 96,
    "technique": { "name": "region", "roi": [0.5, 0.5, 0.5], "r0": 0.3, "a0": 0.3, "l": 0.1, "h": 1.0 } } } ],
  "cues": ["stereo"],
  "trials": { "per_condition": 2, "practice_per_condition": 0, "time_limit_s": 30 },
  "counterbalancing": { "cue_order": "latin_square", "system_order": "alternate", "seed": 1 }
})";
  fs::create_directories(dir / "shots");
  std::ofstream(dir / "feedback.txt") << "ok\n";
  const std::string db = (dir / "s.sqlite").string();
  auto r = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' env 'FOCUS_KEYS=f l l' " + kDriver +
                      " 2 " + (dir / "feedback.txt").string() + " -- " + kExe + " study run " +
                      (dir / "p.json").string() + " --participant live --db " + db +
                      " --screenshots " + (dir / "shots").string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("live updates on a worker thread"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("region placed by keys at"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("region moved at"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "shots" / "trial-1.png"));
  auto store = StudyStore::open(db);
  ASSERT_TRUE(store) << store.error().str();
  const auto rows = store->trialResults().value();
  ASSERT_EQ(rows.size(), 2u);
  for (const TrialRecord& t : rows) {
    EXPECT_EQ(t.technique, "region");
    EXPECT_NE(t.techniqueParams.find("\"r0\""), std::string::npos) << t.techniqueParams;
    EXPECT_FALSE(t.timedOut);
    EXPECT_GT(t.timeS, 0.9);
  }
}

// Esc in a trial asks first (another key goes on), a second Esc ends the session: the trials
// before it are kept, the session is marked aborted and unfinished, and --resume runs the rest.
TEST(StudyWindow, EscEndsTheSessionCleanlyAndItResumes) {
  if (!haveWindowTools()) GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const fs::path dir = fs::temp_directory_path() / "depthcue_study_window_esc";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "p.json") << R"({
  "format": "depthcue-protocol", "version": 1, "name": "esc-test",
  "datasets": [ { "id": "head", "source": "phantom:head:32", "features": "phantom" } ],
  "systems": [ { "system": "xray", "dataset": "head", "settings": { "motion_frames": 4 } } ],
  "cues": ["stereo", "motion"],
  "trials": { "per_condition": 1, "practice_per_condition": 1, "time_limit_s": 30 },
  "display": { "window": [800, 600] },
  "counterbalancing": { "cue_order": "latin_square", "system_order": "alternate", "seed": 1 }
})";
  std::ofstream(dir / "feedback.txt") << "fine\n";
  const std::string db = (dir / "s.sqlite").string();
  const std::string run =
      " -- " + kExe + " study run " + (dir / "p.json").string() + " --participant e1 --db " + db;
  const std::string xvfb = "xvfb-run -a -s '-screen 0 1280x1024x24' ";
  auto r =
      runCommand(xvfb + "env ESC_AT=3 " + kDriver + " 4 " + (dir / "feedback.txt").string() + run);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("session ended early (Esc) after 2 of 4 trials"), std::string::npos)
      << r.err;
  {
    auto store = StudyStore::open(db);
    ASSERT_TRUE(store) << store.error().str();
    EXPECT_EQ(store->trialResults().value().size(), 2u);
    auto s = store->findSession("e1").value().value();
    EXPECT_TRUE(s.abortedAt.has_value());
    EXPECT_FALSE(s.finishedAt.has_value());
  }
  auto again = runCommand(xvfb + "env FIRST=3 " + kDriver + " 4 " +
                          (dir / "feedback.txt").string() + run + " --resume");
  ASSERT_EQ(again.status, 0) << again.out << again.err;
  auto store = StudyStore::open(db);
  ASSERT_TRUE(store);
  const auto rows = store->trialResults().value();
  ASSERT_EQ(rows.size(), 4u);
  for (const TrialRecord& t : rows) EXPECT_GT(t.timeS, 0.9);
  auto s = store->findSession("e1").value().value();
  EXPECT_TRUE(s.finishedAt.has_value());
  EXPECT_EQ(store->feedback(s.sessionId).value().value(), "fine");
}

// SIGINT and SIGTERM end a session as Esc does: committed trials kept, marked aborted, exit
// status 1 with one line naming the signal, and --resume completes it.
TEST(StudyWindow, SignalsEndTheSessionCleanly) {
  const fs::path dir = fs::temp_directory_path() / "depthcue_study_signals";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string protocol = std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/demo.json";
  const std::string db = (dir / "s.sqlite").string();
  for (const std::string sig : {"INT", "TERM"}) {
    const std::string id = "sig-" + sig;
    const std::string run = strf("%s study run %s --participant %s --simulated --db %s",
                                 kExe.c_str(), protocol.c_str(), id.c_str(), db.c_str());
    // The signal comes half a second after the session has opened (its first stdout line),
    // however long the start took on a loaded machine.
    const std::string out = (dir / ("out-" + sig)).string();
    auto r =
        runCommand(strf("(%s --trial-delay-ms 300 > %s & pid=$!; for i in $(seq 600); do "
                        "grep -q 'trials to run' %s && break; sleep 0.05; done; sleep 0.5; "
                        "kill -%s $pid; wait $pid)",
                        run.c_str(), out.c_str(), out.c_str(), sig.c_str()));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("session ended early (SIG" + sig + ")"), std::string::npos) << r.err;
    {
      auto store = StudyStore::open(db);
      ASSERT_TRUE(store);
      auto s = store->findSession(id).value().value();
      EXPECT_TRUE(s.abortedAt.has_value());
      EXPECT_FALSE(s.finishedAt.has_value());
    }
    auto resumed = runCommand(run + " --resume --quiet");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
  }
  auto store = StudyStore::open(db);
  ASSERT_TRUE(store);
  EXPECT_EQ(store->trialResults().value().size(), 24u);
  EXPECT_EQ(store->integrityCheck().value(), "ok");
}

// `depthcue demo --interactive`: the simulated study, then a person's session of the short
// demo protocol in the window, kept in its own database (source 'human'), exported and
// compared; a finished participant is never overwritten; no display is refused up front.
TEST(StudyWindow, InteractiveDemo) {
  if (!haveWindowTools()) GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_demo_interactive_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "feedback.txt") << "a demo comment\n";
  const std::string demo = kExe + " demo --size 24 --participants 2 --no-images --out " +
                           (dir / "out").string() + " --interactive";
  auto r = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' " + kDriver + " 12 " +
                      (dir / "feedback.txt").string() + " -- " + demo);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "your_export" / "trials.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "your_export" / "table4.md"));
  {
    auto store = StudyStore::open((dir / "out" / "your_session.sqlite").string());
    ASSERT_TRUE(store) << store.error().str();
    auto rows = store->trialResults().value();
    ASSERT_EQ(rows.size(), 12u);
    for (const TrialRecord& t : rows) {
      EXPECT_EQ(t.source, "human");
      EXPECT_EQ(t.targetCue, "highlight");
    }
    auto sims = StudyStore::open((dir / "out" / "study.sqlite").string());
    ASSERT_TRUE(sims) << sims.error().str();
    const std::vector<TrialRecord> simRows = sims->trialResults().value();
    EXPECT_EQ(simRows.size(), 84u);
    for (const TrialRecord& t : simRows) EXPECT_EQ(t.source, "scripted");
  }
  auto again = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' " + demo);
  EXPECT_EQ(again.status, 2) << again.err;
  EXPECT_NE(again.err.find("has a finished session"), std::string::npos) << again.err;
  auto store = StudyStore::open((dir / "out" / "your_session.sqlite").string());
  EXPECT_EQ(store->trialResults().value().size(), 12u) << "nothing recorded is lost";
  auto headless = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY " + demo);
  EXPECT_EQ(headless.status, 2);
  EXPECT_NE(headless.err.find("needs a display"), std::string::npos) << headless.err;
}

// A protocol asking for quad-buffer stereo on a display without it (Xvfb) is refused by
// `study check` and by `study run` before any session is recorded: one line naming the protocol
// and the modes left, exit status 2.
TEST(StudyWindow, QuadBufferRefusedBeforeAnythingIsRecorded) {
  if (!haveWindowTools()) GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_study_quad_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string protocol = (dir / "p.json").string();
  std::ofstream(protocol) << R"({"format": "depthcue-protocol", "version": 1, "name": "qb",
 "datasets": [{"id": "d", "source": "phantom:head:16", "features": "phantom"}],
 "systems": [{"system": "volume", "dataset": "d", "settings": {"image_size": 64}}],
 "cues": ["stereo"], "trials": {"per_condition": 1, "practice_per_condition": 0},
 "display": {"stereo_output": "quad_buffer"}})";
  const std::string db = (dir / "s.sqlite").string();
  const std::string xvfb = "xvfb-run -a ";
  for (const std::string& cmd : {strf("%s study check %s", kExe.c_str(), protocol.c_str()),
                                 strf("%s study run %s --participant q1 --db %s", kExe.c_str(),
                                      protocol.c_str(), db.c_str())}) {
    auto r = runCommand(xvfb + cmd);
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(protocol + ": display.stereo_output \"quad_buffer\" is not available"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("anaglyph, side_by_side or interlaced"), std::string::npos) << r.err;
  }
  if (fs::exists(db)) {
    auto store = StudyStore::open(db);
    ASSERT_TRUE(store);
    EXPECT_FALSE(store->findSession("q1").value()) << "a session was recorded";
  }
}

// Without a display a human session is refused before anything is recorded: one line, exit
// status 2, and the same ID can start once a display is there (no empty session to resume).
TEST(StudyWindow, NoDisplayRecordsNothing) {
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_study_nodisplay_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string protocol = std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/demo.json";
  const std::string db = (dir / "s.sqlite").string();
  for (int i = 0; i < 2; ++i) {
    auto r = runCommand(
        strf("env -u DISPLAY -u WAYLAND_DISPLAY %s study run %s --participant p1 --db %s",
             kExe.c_str(), protocol.c_str(), db.c_str()));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("cannot open a window"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("already has a session"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out.find("[study]"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace dc
