// depthcue study run/export driven as a user (and a crash) would: SIGKILL at random moments
// never loses or duplicates a committed trial and --resume completes the session; two
// processes share one database; a full or read-only database stops before the next trial;
// hostile participant IDs are stored verbatim; a bad protocol lists all its errors; a corrupt
// database or a bad --db is refused untouched; a session runs in one process at a time; export
// reads a read-only copy without writing.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "study/data/database.h"
#include "study/data/session.h"
#include "study/data/simulated_observer.h"
#include "study/data/study_store.h"
#include "study/run/dataset_features.h"
#include "study/run/headless_presenter.h"
#include "study/run/trial_runner.h"

namespace dc {
using namespace dc::study;
namespace {

namespace fs = std::filesystem;

struct Child {
  pid_t pid = -1;
  int out = -1;
  int err = -1;
};

struct Finished {
  int status = -1;  // exit status, or 128 + signal
  std::string out, err;
};

// uid ≥ 0: the child drops to that user before exec (root ignores file permissions).
Child spawn(const std::vector<std::string>& args, int uid = -1) {
  int o[2], e[2];
  EXPECT_EQ(pipe(o), 0);
  EXPECT_EQ(pipe(e), 0);
  Child c;
  c.pid = fork();
  if (c.pid == 0) {
    dup2(o[1], 1);
    dup2(e[1], 2);
    close(o[0]);
    close(e[0]);
    if (uid >= 0 &&
        (setgid(static_cast<gid_t>(uid)) != 0 || setuid(static_cast<uid_t>(uid)) != 0)) {
      _exit(126);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(DEPTHCUE_EXE));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DEPTHCUE_EXE, argv.data());
    _exit(127);
  }
  close(o[1]);
  close(e[1]);
  c.out = o[0];
  c.err = e[0];
  return c;
}

std::string drain(int fd) {
  std::string s;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(n));
  close(fd);
  return s;
}

Finished finish(Child c, bool kill9 = false) {
  if (kill9) kill(c.pid, SIGKILL);
  Finished f;
  // Read before waiting so a chatty child never blocks on a full pipe.
  f.out = drain(c.out);
  f.err = drain(c.err);
  int st = 0;
  waitpid(c.pid, &st, 0);
  f.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return f;
}

Finished run(const std::vector<std::string>& args) {
  return finish(spawn(args));
}

// Trial indices the child announced as committed (it prints only after the commit).
std::vector<int> announced(const std::string& out) {
  static const std::regex re(R"(committed \(index (\d+)\))");
  std::vector<int> v;
  for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it) {
    v.push_back(std::stoi((*it)[1]));
  }
  return v;
}

class StudyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("depthcue_study_cli_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    protocol_ = (dir_ / "quick.json").string();
    std::ofstream(protocol_) << R"({
  "format": "depthcue-protocol", "version": 1, "name": "quick",
  "datasets": [{"id": "head", "source": "phantom:head:16", "features": "phantom"}],
  "systems": [{"system": "xray", "dataset": "head"}, {"system": "volume", "dataset": "head"}],
  "cues": ["stereo", "motion", "stereo_motion"],
  "trials": {"per_condition": 2, "practice_per_condition": 0}
})";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string db(const std::string& name = "study.sqlite") const { return (dir_ / name).string(); }
  std::vector<std::string> runArgs(const std::string& id, const std::string& dbPath, int seed,
                                   bool resume, int delayMs = 0) const {
    std::vector<std::string> a{"study", "run",         protocol_, "--participant",     id, "--db",
                               dbPath,  "--simulated", "--seed",  std::to_string(seed)};
    if (resume) a.push_back("--resume");
    if (delayMs) a.insert(a.end(), {"--trial-delay-ms", std::to_string(delayMs)});
    return a;
  }

  fs::path dir_;
  std::string protocol_;
};

constexpr int kTrials = 12;  // 2 systems × 3 cues × 2

struct Row {
  double px, py, pz, time;
  std::string completedAt;
  bool operator==(const Row&) const = default;
};

std::map<int, Row> trialRows(const std::string& path, const std::string& id) {
  std::map<int, Row> rows;
  if (!fs::exists(path)) return rows;  // killed before the file was created
  StoreOptions o;
  o.readOnly = true;
  auto s = StudyStore::open(path, o);
  if (!s) return rows;  // killed before the schema was committed
  auto st = s->database().prepare(
      "SELECT trial_index, placed_x, placed_y, placed_z, time_s, completed_at FROM trial_results "
      "WHERE participant_id = ?");
  EXPECT_TRUE(st && st->bindAll(id));
  while (st->step().value_or(false)) {
    const int i = static_cast<int>(st->getInt64(0));
    EXPECT_EQ(rows.count(i), 0u) << "trial " << i << " stored twice";
    rows[i] =
        Row{st->getDouble(1), st->getDouble(2), st->getDouble(3), st->getDouble(4), st->getText(5)};
  }
  return rows;
}

std::optional<SessionInfo> sessionOf(const std::string& path, const std::string& id) {
  if (!fs::exists(path)) return std::nullopt;
  StoreOptions o;
  o.readOnly = true;
  auto s = StudyStore::open(path, o);
  if (!s) return std::nullopt;  // killed before the schema was committed
  auto f = s->findSession(id);
  return f ? *f : std::nullopt;
}

bool hasSession(const std::string& path, const std::string& id) {
  return sessionOf(path, id).has_value();
}

// Reads the child's stdout up to the end of its first line (the session has started).
std::string readFirstLine(int fd) {
  std::string s;
  char c;
  while (read(fd, &c, 1) == 1) {
    s += c;
    if (c == '\n') break;
  }
  return s;
}

// Kills `c` at a random moment: while trials run (within 160 ms of its first line), or, when
// `startupToo`, a quarter of the time during start-up (schema creation, enrolment). Returns
// what it printed and its status.
Finished killAtRandom(Child c, std::mt19937& rng, int startupMs, bool startupToo) {
  std::string head;
  if (startupToo && rng() % 4 == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(rng() % (startupMs + 1)));
  } else {
    head = readFirstLine(c.out);
    std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 160));
  }
  Finished f = finish(c, true);
  f.out = head + f.out;
  return f;
}

// Checks one interrupted run's effect: every announced trial is stored and earlier committed
// rows are unchanged; returns the rows now stored.
std::map<int, Row> checkAfterRun(const std::string& path, const std::string& id,
                                 const std::vector<int>& announcedNow,
                                 const std::map<int, Row>& before) {
  auto rows = trialRows(path, id);
  for (int i : announcedNow) {
    EXPECT_EQ(rows.count(i), 1u) << "announced trial " << i << " lost (" << id << ")";
  }
  for (const auto& [i, r] : before) {
    EXPECT_EQ(rows.count(i), 1u) << "committed trial " << i << " vanished (" << id << ")";
    if (rows.count(i)) {
      EXPECT_EQ(rows.at(i), r) << "committed trial " << i << " changed";
    }
  }
  return rows;
}

void expectCompleteAsReference(const std::string& path, const std::string& id,
                               const std::map<int, Row>& want) {
  const auto rows = trialRows(path, id);
  ASSERT_EQ(rows.size(), want.size()) << id;
  for (const auto& [i, r] : rows) {
    // The simulated observer answers by seed and trial index: resuming changes nothing.
    EXPECT_EQ(r.px, want.at(i).px) << id << " trial " << i;
    EXPECT_EQ(r.pz, want.at(i).pz) << id << " trial " << i;
    EXPECT_EQ(r.time, want.at(i).time) << id << " trial " << i;
  }
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->integrityCheck().value(), "ok");
  EXPECT_TRUE(s->findSession(id).value()->finishedAt.has_value());
}

TEST_F(StudyCli, SigkillNeverLosesOrDuplicatesATrialAndResumeCompletes) {
  // depthcue study run killed with SIGKILL at random moments (up to twice in each of 5
  // sessions), then --resume: every trial announced as committed is on disk, none twice,
  // committed rows never change, the finished session equals an uninterrupted one, and
  // integrity_check is ok.
  const auto reference = db("reference.sqlite");
  const auto r0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run(runArgs("ref", reference, 5, false)).status, 0);
  const int startupMs = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - r0)
          .count());
  const auto want = trialRows(reference, "ref");
  ASSERT_EQ(want.size(), static_cast<std::size_t>(kTrials));
  std::mt19937 rng(20261212);
  int kills = 0;
  for (int iteration = 0; iteration < 5; ++iteration) {
    const std::string id = "crash-" + std::to_string(iteration);
    // Own file: participant number 1, so the plan equals the reference run's.
    const std::string path = db("crash-" + std::to_string(iteration) + ".sqlite");
    std::map<int, Row> committed;
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (auto done = sessionOf(path, id); done && done->finishedAt) break;  // killed too late
      // In even sessions the first run is killed while its trials run: 12 trials of 40 ms each
      // still lie ahead of its first line, so the kill lands inside the session unless this
      // process is held up for over 300 ms. Other runs may be killed in start-up too (schema
      // creation, enrolment, resume); the third finishes.
      Child c = spawn(runArgs(id, path, 5, hasSession(path, id), 40));
      const bool aimed = attempt == 0 && iteration % 2 == 0;
      const Finished f = attempt < 2 ? killAtRandom(c, rng, startupMs, !aimed) : finish(c);
      committed = checkAfterRun(path, id, announced(f.out), committed);
      if (f.status == 128 + SIGKILL)
        ++kills;
      else
        ASSERT_EQ(f.status, 0) << f.err;
    }
    expectCompleteAsReference(path, id, want);
  }
  EXPECT_GE(kills, 3) << "the first run of an even session was not killed inside it";
}

// The child half of the forked crash test: one session through the library, announcing each
// committed trial on `fd` with an unbuffered write. With holdAfter > 0 it stops after that many
// announcements of this run, blocked on `holdFd` (never written) until it is killed.
[[noreturn]] void forkedSession(const std::string& protocolPath, const std::string& path,
                                const std::string& id, int fd, int holdAfter, int holdFd) {
  auto protocol = loadProtocol(protocolPath);
  if (!protocol || !resolvePhantomFeatures(*protocol)) _exit(3);
  SimulatedObserver observer(5);
  HeadlessOptions h;
  h.realDelayMsPerTrial = 3;
  HeadlessPresenter presenter(observer, h);
  auto store = StudyStore::open(path);
  if (!store) _exit(4);
  auto found = store->findSession(id);
  if (!found) _exit(5);
  if (*found && (*found)->finishedAt) _exit(0);  // killed after the session had finished
  auto session = openSession(*store, *protocol,
                             {id, presenter.source(), presenter.observer(), found->has_value()});
  if (!session) _exit(6);
  RunOptions ro;
  int announcedNow = 0;
  ro.committed = [fd, holdAfter, holdFd, &announcedNow](const TrialProgress& p) {
    const std::string line = "committed (index " + std::to_string(p.trial.index) + ")\n";
    if (write(fd, line.data(), line.size()) < 0) _exit(7);
    if (++announcedNow == holdAfter) {
      char c;
      while (read(holdFd, &c, 1) != 0) {
      }
      _exit(9);  // the parent closed the hold pipe instead of killing
    }
  };
  _exit(runSession(*store, *session, *protocol, presenter, ro) ? 0 : 8);
}

TEST_F(StudyCli, ForkedSessionsSurviveManySigkills) {
  // 40 sessions run in forked children, killed at up to 4 random moments (start-up, between
  // frames, inside commits; in even sessions the first kill while the child waits between two
  // trials) and resumed: the same guarantees as above, many times.
  const auto reference = db("reference.sqlite");
  ASSERT_EQ(run(runArgs("ref", reference, 5, false)).status, 0);
  const auto want = trialRows(reference, "ref");
  ASSERT_EQ(want.size(), static_cast<std::size_t>(kTrials));
  // killAfterUs ≥ 0: SIGKILL after that long; holdAfter > 0: SIGKILL once the child has
  // announced that many trials and waits (so the kill lands mid-session on any machine load).
  auto forkOnce = [&](const std::string& path, const std::string& id, int killAfterUs,
                      int holdAfter) {
    int p[2], hold[2];
    EXPECT_EQ(pipe(p), 0);
    EXPECT_EQ(pipe(hold), 0);
    const pid_t pid = fork();
    if (pid == 0) {
      close(p[0]);
      close(hold[1]);
      forkedSession(protocol_, path, id, p[1], holdAfter, hold[0]);
    }
    close(p[1]);
    close(hold[0]);
    std::string out;
    if (holdAfter > 0) {
      while (static_cast<int>(announced(out).size()) < holdAfter) {
        const std::string line = readFirstLine(p[0]);
        if (line.empty()) break;  // the child ended early: the checks below report it
        out += line;
      }
      kill(pid, SIGKILL);
    } else if (killAfterUs >= 0) {
      std::this_thread::sleep_for(std::chrono::microseconds(killAfterUs));
      kill(pid, SIGKILL);
    }
    out += drain(p[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    close(hold[1]);
    return std::pair<int, std::string>(st, out);
  };
  // Calibrate: how long one uninterrupted forked session takes on this (shared) machine.
  const auto c0 = std::chrono::steady_clock::now();
  ASSERT_EQ(forkOnce(db("calibrate.sqlite"), "cal", -1, 0).first, 0);
  const auto sessionUs = std::max<long>(1000, std::chrono::duration_cast<std::chrono::microseconds>(
                                                  std::chrono::steady_clock::now() - c0)
                                                  .count());
  std::mt19937 rng(4004);
  int kills = 0, midSession = 0;
  for (int iteration = 0; iteration < 40; ++iteration) {
    const std::string id = "fork-" + std::to_string(iteration);
    const std::string path = db("fork-" + std::to_string(iteration) + ".sqlite");
    std::map<int, Row> committed;
    for (int attempt = 0;; ++attempt) {
      // Even sessions: first a kill after trial 1..11. Then (odd sessions: from the start) a
      // kill anywhere in a session's life, start-up included; the fifth run is left alone.
      const bool held = attempt == 0 && iteration % 2 == 0;
      const int holdAfter = held ? 1 + static_cast<int>(rng() % (kTrials - 1)) : 0;
      const int killAt =
          !held && attempt < 4 ? static_cast<int>(rng() % static_cast<unsigned>(sessionUs)) : -1;
      const auto [st, out] = forkOnce(path, id, killAt, holdAfter);
      committed = checkAfterRun(path, id, announced(out), committed);
      if (holdAfter > 0) {
        ASSERT_TRUE(WIFSIGNALED(st)) << "held child status " << st;
        ASSERT_EQ(committed.size(), static_cast<std::size_t>(holdAfter)) << id;
      }
      if (WIFSIGNALED(st)) {
        ++kills;
        if (!committed.empty() && committed.size() < static_cast<std::size_t>(kTrials))
          ++midSession;
        continue;
      }
      ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "child status " << st;
      break;
    }
    expectCompleteAsReference(path, id, want);
  }
  std::printf("[info] %d kills, %d left a session part-done\n", kills, midSession);
}

TEST_F(StudyCli, TwoProcessesShareOneDatabase) {
  // Two sessions at once on one file both complete; a race for the same ID has one winner.
  const auto path = db();
  Child a = spawn(runArgs("alice", path, 1, false, 3));
  Child b = spawn(runArgs("bob", path, 2, false, 3));
  const Finished fa = finish(a), fb = finish(b);
  EXPECT_EQ(fa.status, 0) << fa.err;
  EXPECT_EQ(fb.status, 0) << fb.err;
  EXPECT_EQ(trialRows(path, "alice").size(), static_cast<std::size_t>(kTrials));
  EXPECT_EQ(trialRows(path, "bob").size(), static_cast<std::size_t>(kTrials));
  Child c = spawn(runArgs("carol", path, 3, false, 3));
  Child d = spawn(runArgs("carol", path, 4, false, 3));
  const Finished fc = finish(c), fd = finish(d);
  EXPECT_EQ(std::multiset<int>({fc.status, fd.status}), std::multiset<int>({0, 2}))
      << fc.err << fd.err;
  EXPECT_NE((fc.err + fd.err).find("already has a session"), std::string::npos);
  EXPECT_EQ(trialRows(path, "carol").size(), static_cast<std::size_t>(kTrials));
  auto s = StudyStore::open(path);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->integrityCheck().value(), "ok");
  EXPECT_EQ(s->database()
                .queryText("SELECT group_concat(number) FROM "
                           "(SELECT number FROM participants ORDER BY number)")
                ->value(),
            "1,2,3");
}

TEST_F(StudyCli, FullDiskStopsBeforeTheNextTrialAndLosesNothing) {
  // A database capped at a few pages fails at some trial with a clear error (exit 1); every
  // trial announced before is stored, nothing after was run; --resume then completes it.
  const auto path = db();
  auto args = runArgs("p", path, 1, false);
  args.insert(args.end(), {"--db-max-pages", "16"});
  const Finished f = run(args);
  ASSERT_EQ(f.status, 1) << f.out << f.err;
  EXPECT_NE(f.err.find("was not saved, session stopped"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("full"), std::string::npos) << f.err;
  const auto done = announced(f.out);
  ASSERT_FALSE(done.empty()) << "cap too small to store any trial: " << f.err;
  ASSERT_LT(done.size(), static_cast<std::size_t>(kTrials));
  EXPECT_EQ(trialRows(path, "p").size(), done.size());
  const Finished r = run(runArgs("p", path, 1, true));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(announced(r.out).front(), static_cast<int>(done.size()));
  EXPECT_EQ(trialRows(path, "p").size(), static_cast<std::size_t>(kTrials));
}

TEST_F(StudyCli, ReadOnlyDatabaseIsRefusedBeforeAnyTrial) {
  // A database file (and folder) without write permission is refused with a clear error
  // before any trial is shown; what it holds is untouched. As root, the run drops to nobody.
  const auto path = db();
  ASSERT_EQ(run(runArgs("first", path, 1, false)).status, 0);
  ASSERT_FALSE(fs::exists(path + "-wal"));  // the last connection checkpointed and cleaned up
  chmod(path.c_str(), 0444);
  chmod(dir_.c_str(), 0555);
  const int uid = geteuid() == 0 ? 65534 : -1;
  const Finished f = finish(spawn(runArgs("second", path, 2, false), uid));
  chmod(dir_.c_str(), 0755);
  chmod(path.c_str(), 0644);
  if (f.status == 126) GTEST_SKIP() << "cannot drop root privileges here";
  EXPECT_EQ(f.status, 1) << f.out << f.err;
  EXPECT_NE(f.err.find(path + ": database is read-only; no trial can be recorded"),
            std::string::npos)
      << f.err;
  EXPECT_TRUE(announced(f.out).empty());
  EXPECT_FALSE(hasSession(path, "second"));
  EXPECT_EQ(trialRows(path, "first").size(), static_cast<std::size_t>(kTrials));
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

timespec modified(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(stat(path.c_str(), &st), 0) << path;
  return st.st_mtim;
}

bool sameTime(timespec a, timespec b) {
  return a.tv_sec == b.tv_sec && a.tv_nsec == b.tv_nsec;
}

int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST_F(StudyCli, CorruptDatabaseIsRefusedAndNeverWritten) {
  // A session database with bytes overwritten mid-file (its own integrity check fails): a
  // new session and an export are refused with exit 2 and one line naming the file, and the
  // file's bytes and modification time stay as they were.
  const auto path = db();
  ASSERT_EQ(run(runArgs("first", path, 1, false)).status, 0);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const auto size = static_cast<std::streamoff>(f.tellg());
    ASSERT_GT(size, 3 * 4096);
    f.seekp(size / 2 - 2048);
    const std::string junk(4096, '\xA5');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  {
    auto d = db::Database::open(path, db::OpenMode::kReadOnlyImmutable);
    ASSERT_TRUE(d);
    auto check = d->queryText("PRAGMA integrity_check");
    EXPECT_TRUE(!check || check->value_or("") != "ok") << "the damage went unnoticed";
  }
  const std::string before = fileBytes(path);
  const timespec mtime = modified(path);
  const Finished f = run(runArgs("second", path, 2, false));
  EXPECT_EQ(f.status, 2) << f.out << f.err;
  EXPECT_EQ(f.err.find("depthcue: " + path + ": database is corrupt"), 0u) << f.err;
  EXPECT_EQ(lines(f.err), 1) << f.err;
  EXPECT_TRUE(announced(f.out).empty());
  const Finished r = run(runArgs("first", path, 1, true));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("database is corrupt"), std::string::npos) << r.err;
  const Finished e = run({"study", "export", "--db", path, "--out", db("export")});
  EXPECT_EQ(e.status, 2) << e.err;
  EXPECT_EQ(e.err.find("depthcue: " + path + ": database is corrupt"), 0u) << e.err;
  EXPECT_EQ(fileBytes(path), before);
  EXPECT_TRUE(sameTime(modified(path), mtime));
}

TEST_F(StudyCli, ASessionRunsInOneProcessAtATime) {
  // While one process runs a session, a --resume of it is refused at once (exit 2, one line)
  // and the first goes on; a lock held by another process (here the test) refuses it too;
  // after the holder is killed the session resumes and completes.
  const auto path = db();
  Child a = spawn(runArgs("p", path, 1, false, 1000));
  ASSERT_NE(readFirstLine(a.out).find("[study] participant"), std::string::npos);
  const Finished b = run(runArgs("p", path, 1, true));
  int st = 0;
  EXPECT_EQ(waitpid(a.pid, &st, WNOHANG), 0) << "the first run ended before the second";
  EXPECT_EQ(b.status, 2) << b.out << b.err;
  EXPECT_NE(b.err.find(path + ": the session of participant \"p\" is being run by another "
                              "process"),
            std::string::npos)
      << b.err;
  EXPECT_EQ(lines(b.err), 1) << b.err;
  EXPECT_TRUE(announced(b.out).empty());
  EXPECT_EQ(finish(a, true).status, 128 + SIGKILL);
  const auto session = sessionOf(path, "p");
  ASSERT_TRUE(session);
  {
    auto held = SessionLock::acquire(path, session->sessionId, "p");
    ASSERT_TRUE(held) << held.error().str();
    const Finished c = run(runArgs("p", path, 1, true));
    EXPECT_EQ(c.status, 2) << c.err;
    EXPECT_NE(c.err.find("is being run by another process"), std::string::npos) << c.err;
  }
  const Finished d = run(runArgs("p", path, 1, true));
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(trialRows(path, "p").size(), static_cast<std::size_t>(kTrials));
}

TEST_F(StudyCli, ExportReadsAReadOnlyCopyWithoutTouchingIt) {
  // A database without write permission in a folder without it exports: the open is
  // immutable and read-only, so the file's bytes and mtime stay and no -wal or -shm appears
  // (as root, where permissions do not stop writes, and as nobody, where they do).
  const auto original = db();
  ASSERT_EQ(run(runArgs("first", original, 1, false)).status, 0);
  const fs::path roDir = dir_ / "ro";
  fs::create_directories(roDir);
  const std::string path = (roDir / "study.sqlite").string();
  fs::copy_file(original, path);
  const fs::path outDir = dir_ / "out";
  fs::create_directories(outDir);
  chmod(outDir.c_str(), 0777);
  chmod(path.c_str(), 0444);
  chmod(roDir.c_str(), 0555);
  const std::string before = fileBytes(path);
  const timespec mtime = modified(path);
  const Finished e = run({"study", "export", "--db", path, "--out", (outDir / "root").string()});
  const Finished n =
      finish(spawn({"study", "export", "--db", path, "--out", (outDir / "nobody").string()},
                   geteuid() == 0 ? 65534 : -1));
  const bool wal = fs::exists(path + "-wal"), shm = fs::exists(path + "-shm");
  chmod(roDir.c_str(), 0755);
  chmod(path.c_str(), 0644);
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_TRUE(fs::exists(outDir / "root" / "trials.csv"));
  EXPECT_FALSE(wal);
  EXPECT_FALSE(shm);
  EXPECT_EQ(fileBytes(path), before);
  EXPECT_TRUE(sameTime(modified(path), mtime));
  if (n.status != 126) {
    EXPECT_EQ(n.status, 0) << n.err;
    EXPECT_TRUE(fs::exists(outDir / "nobody" / "trials.csv"));
  }
}

TEST_F(StudyCli, DbThatIsNotADatabaseFileIsBadInput) {
  // --db naming a text file, a folder or a file in a missing folder: exit 2 and one line
  // naming it, for study run and study export; the text file is left as it was.
  const std::string text = (dir_ / "notes.txt").string();
  std::ofstream(text) << "not a database, just some notes that are long enough to read\n";
  const std::string before = fileBytes(text);
  const std::string missing = (dir_ / "nowhere" / "study.sqlite").string();
  struct Case {
    std::string path, expect;
  } cases[] = {
      {text, text + ": is not an SQLite database"},
      {dir_.string(), dir_.string() + ": is a folder, not a study database file"},
      {missing, missing + ": folder '" + (dir_ / "nowhere").string() + "' does not exist"}};
  for (const auto& c : cases) {
    const Finished r = run(runArgs("p", c.path, 1, false));
    EXPECT_EQ(r.status, 2) << c.path << r.err;
    EXPECT_EQ(r.err, "depthcue: " + c.expect + "\n") << c.path;
    const Finished e = run({"study", "export", "--db", c.path, "--out", db("o")});
    EXPECT_EQ(e.status, 2) << c.path << e.err;
    EXPECT_EQ(lines(e.err), 1) << e.err;
  }
  EXPECT_EQ(fileBytes(text), before);
  EXPECT_FALSE(fs::exists(dir_ / "nowhere"));
}

TEST_F(StudyCli, HostileParticipantIdsAreStoredVerbatim) {
  // Quotes, semicolons, SQL, unicode, path separators and shell characters are data: stored
  // byte for byte, exported quoted, and no file is created from them.
  const std::vector<std::string> ids{
      "O'Brien \"Bob\"",  "x'; DROP TABLE trials;--", "../../escape", "a/b\\c",
      "Zoë-名前-🙂", "$(touch pwned)",           "p,1;2"};
  const auto path = db();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const Finished f = run(runArgs(ids[i], path, static_cast<int>(i + 1), false));
    ASSERT_EQ(f.status, 0) << ids[i] << ": " << f.err;
  }
  for (const auto& id : ids)
    EXPECT_EQ(trialRows(path, id).size(), static_cast<std::size_t>(kTrials)) << id;
  const Finished again = run(runArgs(ids[1], path, 9, false));
  EXPECT_EQ(again.status, 2);
  const auto out = (dir_ / "export").string();
  const Finished e = run({"study", "export", "--db", path, "--out", out});
  ASSERT_EQ(e.status, 0) << e.err;
  std::ifstream csv(fs::path(out) / "trials.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), {});
  EXPECT_NE(text.find("\"O'Brien \"\"Bob\"\"\","), std::string::npos);
  EXPECT_NE(text.find("\"p,1;2\","), std::string::npos);
  EXPECT_NE(text.find("\nZoë-名前-🙂,"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'),
            1 + static_cast<long>(ids.size()) * kTrials);
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
    files.insert(fs::relative(entry.path(), dir_).string());
  }
  // Only the database (with its WAL files) and the export folder: nothing named by an ID.
  for (const auto& f : files) {
    EXPECT_TRUE(f == "quick.json" || f.starts_with("study.sqlite") || f.starts_with("export")) << f;
  }
  EXPECT_TRUE(files.count("export/trials.csv"));
  EXPECT_FALSE(fs::exists("pwned"));
}

TEST_F(StudyCli, BadProtocolListsAllItsErrors) {
  // Every mistake is reported as "depthcue: FILE:LINE: ...", then a count; exit 2, no database.
  const auto bad = (dir_ / "bad.json").string();
  std::ofstream(bad) << R"({
  "format": "depthcue-protocol",
  "version": 1,
  "name": "bad",
  "speed": 3,
  "datasets": [{"id": "ct", "source": "nowhere.nrrd", "features": [{"id": "a", "unit": [0, 0, 7]}]}],
  "systems": [{"system": "xray", "dataset": "ct", "settings": {"stereo_angle_deg": true}}],
  "cues": ["stereo", "taste"],
  "trials": {"per_condition": -1},
  "display": {"refresh_hz": "fast"}
})";
  const Finished f = run({"study", "run", bad, "--participant", "p", "--db", db(), "--simulated"});
  EXPECT_EQ(f.status, 2);
  for (const char* want :
       {":5: unknown key \"speed\"", ":6: data set file does not exist",
        ":6: datasets[0].features[0].unit[2] = 7 is outside [0, 1]",
        ":7: systems[0].settings.stereo_angle_deg must be a number", ":8: cues[1] = \"taste\"",
        ":9: trials.per_condition = -1", ":10: display.refresh_hz must be a number"}) {
    EXPECT_NE(f.err.find("depthcue: " + bad + want), std::string::npos) << want << "\n" << f.err;
  }
  EXPECT_NE(f.err.find("depthcue: 7 problems in the protocol"), std::string::npos) << f.err;
  EXPECT_EQ(std::count(f.err.begin(), f.err.end(), '\n'), 8) << f.err;
  EXPECT_FALSE(fs::exists(db()));
}

TEST_F(StudyCli, ProtocolDataIsCheckedBeforeAnySession) {
  // An unknown transfer function, dims that disagree with the file (both values given) and a
  // voxel feature outside the file's dims are each reported on their line, by study run
  // (exit 2, no database) and by study check; without dims the file's place the voxels.
  const auto bad = (dir_ / "data.json").string();
  std::ofstream(bad) << R"({
  "format": "depthcue-protocol", "version": 1, "name": "data",
  "datasets": [
    {"id": "a", "source": "phantom:head:16", "dims": [16, 16, 20], "features": "phantom"},
    {"id": "b", "source": "phantom:head:16", "features": [
      {"id": "in", "voxel": [7.5, 7.5, 7.5]},
      {"id": "out", "voxel": [3, 40, 3]}]}],
  "systems": [{"system": "volume", "dataset": "a", "settings": {"transfer_function": "bony"}},
              {"system": "xray", "dataset": "b"}],
  "cues": ["stereo"], "trials": {"per_condition": 1}
})";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"study", "run", bad, "--participant", "p", "--db", db(),
                                 "--simulated"},
        std::vector<std::string>{"study", "check", bad}}) {
    const Finished f = run(args);
    EXPECT_EQ(f.status, 2) << args[1];
    for (const char* want :
         {":4: data set \"a\": dims [16, 16, 20] given, but the file has [16, 16, 16]",
          ":7: feature \"out\" at voxel [3, 40, 3] lies outside data set \"b\"",
          ":8: systems[0].settings.transfer_function \"bony\" is neither a preset"}) {
      EXPECT_NE(f.err.find("depthcue: " + bad + want), std::string::npos)
          << args[1] << ": " << want << "\n"
          << f.err;
    }
    EXPECT_NE(f.err.find("3 problems in the protocol"), std::string::npos) << f.err;
  }
  EXPECT_FALSE(fs::exists(db()));
}

TEST_F(StudyCli, StudyCheckPrintsThePlan) {
  // study check on the demo: its data set as read, the six conditions, each participant's
  // orders and trial count, the preparation; exit 0.
  const Finished f =
      run({"study", "check", std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/demo.json"});
  ASSERT_EQ(f.status, 0) << f.err;
  for (const char* want :
       {"target cue highlight", "data set \"head\": phantom:head:64, 64 x 64 x 64 voxels",
        "conditions (6): xray stereo, xray motion, xray stereo_motion, volume stereo",
        "participant 1: systems xray, volume; cues ", "participant 2: systems volume, xray",
        "participant 6: ", "12 trials (0 practice)", "preparation per session: ", "protocol OK"}) {
    EXPECT_NE(f.out.find(want), std::string::npos) << want << "\n" << f.out;
  }
}

TEST_F(StudyCli, UsageErrors) {
  // Wrong option combinations, unknown resume and a missing script are clear usage errors.
  EXPECT_EQ(
      run({"study", "run", protocol_, "--participant", "p", "--db", db(), "--headless"}).status, 2);
  const Finished r = run(runArgs("nobody", db(), 1, true));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no session to resume"), std::string::npos) << r.err;
  const Finished s = run({"study", "run", protocol_, "--participant", "p", "--db", db(),
                          "--headless", "--script", (dir_ / "none.txt").string()});
  EXPECT_EQ(s.status, 2);
  EXPECT_NE(s.err.find("none.txt: file does not exist"), std::string::npos) << s.err;
  const Finished ex = run({"study", "export", "--db", db("absent.sqlite"), "--out", db("o")});
  EXPECT_NE(ex.status, 0);
  EXPECT_FALSE(fs::exists(db("absent.sqlite")));
}

TEST_F(StudyCli, ScriptedReplayRunsAndFeedbackIsStored) {
  // A replay file places the markers it says and its feedback line is stored.
  const auto script = (dir_ / "script.txt").string();
  {
    std::ofstream f(script);
    f << "feedback stereo; was \"easy\"\n";
    for (int i = 0; i < kTrials; ++i) f << "trial\n0.5 aim 0 0 0.01\n1.0 confirm\n";
  }
  const Finished f = run({"study", "run", protocol_, "--participant", "s1", "--db", db(),
                          "--headless", "--script", script});
  ASSERT_EQ(f.status, 0) << f.err;
  auto s = StudyStore::open(db());
  ASSERT_TRUE(s);
  auto rows = s->trialResults();
  ASSERT_EQ(rows->size(), static_cast<std::size_t>(kTrials));
  for (const auto& r : *rows) {
    EXPECT_NEAR(r.distance, 0.01, 1e-9);
    EXPECT_NEAR(r.timeS, 1.0, 1.0 / 60 + 1e-9);
    EXPECT_EQ(r.source, "scripted");
  }
  auto ses = s->findSession("s1").value().value();
  EXPECT_EQ(s->feedback(ses.sessionId).value().value(), "stereo; was \"easy\"");
  EXPECT_EQ(ses.observer, "script:" + script);
}

TEST_F(StudyCli, DemoRunsTheStudyAndExportsIt) {
  // depthcue demo writes the phantom outputs, a database of simulated participants' trials
  // (42 per participant, all scripted, integrity ok) and the study export.
  const auto out = (dir_ / "demo").string();
  const Finished f = run({"demo", "--size", "24", "--participants", "2", "--out", out});
  ASSERT_EQ(f.status, 0) << f.err;
  for (const char* name :
       {"phantom_info.json", "phantom_slices.png", "xray_left.png", "xray_right.png",
        "volume_left.png", "volume_right.png", "replication.json", "export/trials.csv",
        "export/table4.md", "export/anova.json", "export/accuracy_boxplot.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / name)) << name;
  }
  auto s = StudyStore::open((fs::path(out) / "study.sqlite").string());
  ASSERT_TRUE(s) << s.error().str();
  auto rows = s->trialResults();
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 84u);
  for (const auto& r : *rows) EXPECT_EQ(r.source, "scripted");
  EXPECT_EQ(s->integrityCheck().value(), "ok");
}

TEST_F(StudyCli, TwoStationsMergeOnceAndExport) {
  // Simulated stations with a colliding ID merge only once the stations are named, every
  // trial arrives once (counts and integrity_check printed), a re-merge adds nothing and
  // leaves the file alone, and the merged file exports with both stations' participants.
  const std::string a = db("north.sqlite"), b = db("south.sqlite"), all = db("all.sqlite");
  ASSERT_EQ(run(runArgs("P1", a, 1, false)).status, 0);
  ASSERT_EQ(run(runArgs("P2", a, 2, false)).status, 0);
  std::vector<std::string> south = runArgs("P1", b, 3, false);
  south.insert(south.end(), {"--station", "south"});
  const Finished sb = run(south);
  ASSERT_EQ(sb.status, 0) << sb.err;

  // A third station that names none: its P1 and north's P1 cannot be told apart.
  const std::string west = db("west.sqlite");
  ASSERT_EQ(run(runArgs("P1", west, 4, false)).status, 0);
  const Finished unnamed = run({"study", "merge", "--out", all, a, west});
  EXPECT_EQ(unnamed.status, 2);
  EXPECT_NE(unnamed.err.find("participant \"P1\" with no station named is also in"),
            std::string::npos)
      << unnamed.err;
  EXPECT_NE(unnamed.err.find("--station"), std::string::npos) << unnamed.err;
  EXPECT_FALSE(fs::exists(all));
  const Finished refused = run({"study", "merge", "--out", all, a, b, "--station", "south"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--station is given 1 times for 2 inputs"), std::string::npos)
      << refused.err;
  std::vector<std::string> mergeArgs{"study", "merge",     "--out", all,         a,
                                     b,       "--station", "north", "--station", "south"};
  const Finished m = run(mergeArgs);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.out.find("north.sqlite: 2 sessions, 24 trials"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("south.sqlite: 1 sessions, 12 trials"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("after: 3 sessions, 36 trials, 36 frame timings"), std::string::npos)
      << m.out;
  EXPECT_NE(m.out.find("integrity_check ok"), std::string::npos) << m.out;
  const std::string merged = fileBytes(all);
  const Finished again = run(mergeArgs);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("added: 0 sessions, 0 trials"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("the file is unchanged"), std::string::npos) << again.out;
  EXPECT_EQ(fileBytes(all), merged);

  const fs::path out = dir_ / "export";
  const Finished ex = run({"study", "export", "--db", all, "--out", out.string()});
  ASSERT_EQ(ex.status, 0) << ex.err;
  EXPECT_NE(ex.out.find("36 scripted trials"), std::string::npos) << ex.out;
  // Progress on stderr, a line per step (not a terminal), none with --quiet.
  EXPECT_NE(ex.err.find("study export: 4/4 time box plot"), std::string::npos) << ex.err;
  const Finished quiet =
      run({"study", "export", "--db", all, "--out", (dir_ / "quiet").string(), "--quiet"});
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("study export:"), std::string::npos) << quiet.err;
  std::ifstream csv(out / "trials.csv");
  std::string header, line;
  std::getline(csv, header);
  std::map<std::string, int> perStation;
  const auto stationAt =
      std::count(header.begin(), header.begin() + header.find(",station"), ',') + 1;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_GT(f.size(), static_cast<std::size_t>(stationAt)) << line;
    perStation[f[0] + "@" + f[stationAt]]++;
  }
  EXPECT_EQ(perStation,
            (std::map<std::string, int>{{"P1@north", 12}, {"P2@north", 12}, {"P1@south", 12}}));
}

TEST_F(StudyCli, MergeRefusesBadInputsInOneLine) {
  // Different protocols (both hashes named), an output that is an input, a missing or
  // non-database input and a bad station name: one line on stderr each, exit status 2.
  const std::string a = db("a.sqlite"), c = db("c.sqlite"), all = db("all.sqlite");
  ASSERT_EQ(run(runArgs("P1", a, 1, false)).status, 0);
  const std::string other = (dir_ / "other.json").string();
  {
    std::ifstream in(protocol_);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("\"quick\""), 7, "\"other\"");
    std::ofstream(other) << text;
  }
  ASSERT_EQ(run({"study", "run", other, "--participant", "P9", "--db", c, "--simulated"}).status,
            0);
  const std::string junk = db("junk.sqlite");
  std::ofstream(junk) << "this is not an SQLite database, only some text in a file";
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases{
      {{"study", "merge", "--out", all, a, c}, "holds protocol \"other\" (hash "},
      {{"study", "merge", "--out", a, a}, "--out is also an input"},
      {{"study", "merge", "--out", all, db("none.sqlite")}, "none.sqlite"},
      {{"study", "merge", "--out", all, junk}, "junk.sqlite: is not an SQLite database"},
      {{"study", "merge", "--out", all, a, "--station", "a b"}, "--station must be"},
      {{"study", "run", protocol_, "--participant", "x", "--db", db("x.sqlite"), "--simulated",
        "--station", "a/b"},
       "--station must be"}};
  for (const Case& k : cases) {
    const Finished f = run(k.args);
    EXPECT_EQ(f.status, 2) << k.needle << ": " << f.err;
    EXPECT_NE(f.err.find(k.needle), std::string::npos) << f.err;
    EXPECT_EQ(std::count(f.err.begin(), f.err.end(), '\n'), 1) << f.err;
  }
  EXPECT_FALSE(fs::exists(all));
  EXPECT_FALSE(fs::exists(db("x.sqlite")));
}

}  // namespace
}  // namespace dc
