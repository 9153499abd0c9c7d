// depthcue study run PROTOCOL --participant ID --db FILE [--headless --script FILE |
//   --simulated --seed N] [--resume];  depthcue study export --db FILE --out DIR;
// depthcue study check PROTOCOL [--participants N]
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "study/data/cursor_script.h"
#include "study/data/session.h"
#include "study/data/simulated_observer.h"
#include "study/data/study_store.h"
#include "study/run/commands.h"
#include "study/run/dataset_features.h"
#include "study/run/headless_presenter.h"
#include "study/run/protocol_resources.h"
#include "study/run/session_stop.h"
#include "study/run/study_export.h"
#include "study/run/trial_runner.h"
#include "study/run/viewer_presenter.h"
#include "viewer/stereo_options.h"
#include "volume/base/format.h"

namespace dc::study::cli {
namespace {

struct RunOpts {
  std::string protocol, participant, db, script, feedback, screenshots;
  bool headless = false, simulated = false, resume = false, quiet = false;
  std::uint64_t seed = 1;
  int trialDelayMs = 0;
  std::int64_t dbMaxPages = 0;
  double stallProbability = 0.0;
};

int reportAll(const std::vector<Error>& errors, const char* what) {
  for (const Error& e : errors) std::fprintf(stderr, "depthcue: %s\n", e.str().c_str());
  if (errors.size() > 1)
    std::fprintf(stderr, "depthcue: %zu problems in the %s\n", errors.size(), what);
  return errors.empty() ? 1 : errors.front().exitStatus();
}

int runStudy(const RunOpts& o) {
  if (o.headless && o.simulated)
    return report(badUsage("use --headless --script FILE or --simulated, not both").error());
  if (o.headless && o.script.empty())
    return report(badUsage("--headless needs --script FILE").error());
  if (!o.script.empty() && !o.headless)
    return report(badUsage("--script needs --headless").error());
  if (auto ok = checkParticipantId(o.participant); !ok) return report(ok.error());
  auto protocol = loadProtocol(o.protocol);
  if (!protocol) return reportAll(protocol.error(), "protocol");
  if (auto r = resolvePhantomFeatures(*protocol); !r) return report(r.error());
  // Everything that needs the data, before any session record exists.
  if (auto errors = checkProtocolResources(*protocol); !errors.empty())
    return reportAll(errors, "protocol");

  std::unique_ptr<Observer> observer;
  std::unique_ptr<StimulusPresenter> presenter;
  if (o.simulated || o.headless) {
    if (o.simulated) {
      observer = std::make_unique<SimulatedObserver>(o.seed);
    } else {
      auto script = loadCursorScript(o.script);
      if (!script) return reportAll(script.error(), "script");
      observer = std::make_unique<ScriptedObserver>(std::move(*script));
    }
    HeadlessOptions h;
    h.refreshHz = protocol->display.refreshHz;
    h.seed = o.seed;
    h.realDelayMsPerTrial = o.trialDelayMs;
    h.stallProbability = o.stallProbability;
    h.feedback = o.feedback;
    presenter = std::make_unique<HeadlessPresenter>(*observer, h);
  } else {
    auto p = makeViewerPresenter(*protocol, o.screenshots);
    if (!p) return report(p.error());
    presenter = std::move(*p);
  }

  StoreOptions so;
  if (o.dbMaxPages > 0) so.maxPageCount = o.dbMaxPages;
  auto store = StudyStore::open(o.db, so);
  if (!store) return report(store.error());
  SessionRequest req{o.participant, presenter->source(), presenter->observer(), o.resume};
  auto session = openSession(*store, *protocol, req);
  if (!session) return report(session.error());
  if (!o.quiet) {
    std::printf(
        "[study] participant \"%s\" (number %d, %s), session %lld%s: %zu of %zu trials to run\n",
        o.participant.c_str(), session->info.participantNumber, session->info.source.c_str(),
        static_cast<long long>(session->info.sessionId), session->resumed ? " resumed" : "",
        session->remaining.size(), session->plan.trials.size());
    std::fflush(stdout);
  }
  RunOptions ro;
  ro.committed = [&o](const TrialProgress& p) {
    // Printed only after the commit: a line here means the trial is on disk.
    std::printf("[study] trial %d/%d committed (index %d): %s %s %s%s, distance %.4f, %.1f s\n",
                p.done, p.total, p.trial.index, std::string(toString(p.trial.system)).c_str(),
                std::string(toString(p.trial.cue)).c_str(), p.trial.feature.c_str(),
                p.trial.isPractice ? " (practice)" : "", p.distance, p.outcome.timeS);
    std::fflush(stdout);
    (void)o;
  };
  if (o.quiet) ro.committed = nullptr;
  // From here Ctrl+C and SIGTERM end the session after its last committed trial.
  installStopSignals();
  auto summary = runSession(*store, *session, *protocol, *presenter, ro);
  if (!summary) return report(summary.error());
  if (summary->aborted) {
    const int sig = stopSignal();
    std::fprintf(
        stderr,
        "depthcue: session ended early (%s) after %d of %d trials; every committed "
        "trial is kept: continue with --resume\n",
        sig == 0   ? "Esc"
        : sig == 2 ? "SIGINT"
                   : "SIGTERM",
        summary->trialsTotal - static_cast<int>(session->remaining.size()) + summary->trialsRun,
        summary->trialsTotal);
    return 1;
  }
  if (!o.quiet) {
    std::printf("[study] session complete: %d trials run now, %d in all\n", summary->trialsRun,
                summary->trialsTotal);
  }
  return 0;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : ", ") + p;
  return s;
}

// Images one session prepares and keeps per condition, and their pixels (an estimate: eyes of
// image_size² RGB floats; X-ray radiographs are image_size wide and usually less high).
struct Preparation {
  int images = 0;
  double bytes = 0;
};

Preparation preparation(const Protocol& p) {
  Preparation out;
  const int volumeFrames = viewer::StereoOptions{}.frames;
  for (const SystemSpec& s : p.systems) {
    const double eye = 3.0 * 4.0 * s.volume.imageSize * s.volume.imageSize;
    for (Cue c : p.cues) {
      const bool two = needsSecondEye(c), motion = needsSequence(c);
      const int frames = !motion                          ? 1
                         : s.system == StudySystem::kXray ? s.xray.motionFrames
                                                          : volumeFrames;
      const int n = frames * (two ? 2 : 1);
      out.images += n;
      out.bytes += n * eye;
    }
  }
  return out;
}

int runCheck(const std::string& path, int participants) {
  auto protocol = loadProtocol(path);
  if (!protocol) return reportAll(protocol.error(), "protocol");
  std::vector<Error> errors;
  if (auto r = resolvePhantomFeatures(*protocol); !r) errors.push_back(r.error());
  std::vector<DatasetFacts> facts;
  for (Error& e : checkProtocolResources(*protocol, &facts)) errors.push_back(std::move(e));
  if (!errors.empty()) return reportAll(errors, "protocol");
  const Protocol& p = *protocol;
  std::printf("protocol \"%s\" (%s): target cue %s\n", p.name.c_str(), path.c_str(),
              std::string(toString(p.trials.targetCue)).c_str());
  for (const DatasetFacts& f : facts) {
    const DatasetSpec* d = p.dataset(f.id);
    std::printf(
        "data set \"%s\": %s, %lld x %lld x %lld voxels, spacing %g x %g x %g mm, %zu "
        "features\n",
        f.id.c_str(), d->source.c_str(), static_cast<long long>(f.dims[0]),
        static_cast<long long>(f.dims[1]), static_cast<long long>(f.dims[2]), f.spacingMm[0],
        f.spacingMm[1], f.spacingMm[2], d->features.size());
  }
  std::vector<std::string> conditions;
  for (const SystemSpec& s : p.systems)
    for (Cue c : p.cues)
      conditions.push_back(std::string(toString(s.system)) + " " + std::string(toString(c)));
  std::printf("conditions (%zu): %s\n", conditions.size(), joined(conditions).c_str());
  // By default one full Latin square of cue orders, in both system orders.
  if (participants == 0) participants = std::max(2, 2 * static_cast<int>(p.cues.size()));
  for (int n = 1; n <= participants; ++n) {
    auto plan = makeSessionPlan(p, n);
    if (!plan) return report(plan.error());
    std::vector<std::string> systems, cues;
    for (StudySystem s : plan->systemOrder) systems.push_back(std::string(toString(s)));
    for (Cue c : plan->cueOrder) cues.push_back(std::string(toString(c)));
    int practice = 0;
    for (const PlannedTrial& t : plan->trials) practice += t.isPractice ? 1 : 0;
    std::printf("participant %d: systems %s; cues %s; %zu trials (%d practice)\n", n,
                joined(systems).c_str(), joined(cues).c_str(), plan->trials.size(), practice);
  }
  const Preparation prep = preparation(p);
  std::printf(
      "preparation per session: %d images (radiographs and renderings), about %.0f MiB "
      "if all are kept; time not estimated (it depends on this machine)\n",
      prep.images, prep.bytes / (1024.0 * 1024.0));
  std::printf("protocol OK\n");
  return 0;
}

int runExport(const std::string& dbPath, const std::string& outDir, const std::string& source) {
  auto trials = readStudyTrials(dbPath, source);
  if (!trials) return report(trials.error());
  if (auto w = exportStudy(*trials, outDir); !w) return report(w.error());
  std::printf("[export] %zu %s trials from %s: tables, ANOVAs and box plots in %s\n",
              trials->size(), trials->empty() ? "" : trials->front().source.c_str(), dbPath.c_str(),
              outDir.c_str());
  return 0;
}

void registerRun(CLI::App& study, Action& selected) {
  auto o = std::make_shared<RunOpts>();
  CLI::App* run = study.add_subcommand("run", "run one participant's session of a protocol");
  run->add_option("protocol", o->protocol, "protocol file (JSON)")->required();
  run->add_option("--participant", o->participant, "participant ID (stored verbatim)")->required();
  run->add_option("--db", o->db, "study database (SQLite; created when absent)")->required();
  run->add_flag("--headless", o->headless, "no window: replay a cursor script (--script)");
  run->add_option("--script", o->script, "cursor replay file (with --headless)");
  run->add_flag("--simulated", o->simulated, "no window: a simulated observer answers");
  run->add_option("--seed", o->seed, "simulated observer's seed")->capture_default_str();
  run->add_flag("--resume", o->resume, "continue this participant's interrupted session");
  run->add_option("--feedback", o->feedback, "end-of-session comments (scripted runs)");
  run->add_flag("--quiet", o->quiet, "no progress lines");
  run->add_option("--screenshots", o->screenshots,
                  "the window saves the first frame of each kind of screen as DIR/KIND.png")
      ->group("Testing");
  run->add_option("--trial-delay-ms", o->trialDelayMs, "testing: real pause before each trial")
      ->check(CLI::Range(0, 60000))
      ->group("Testing");
  run->add_option("--db-max-pages", o->dbMaxPages, "testing: cap the database (full disk)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40))
      ->group("Testing");
  run->add_option("--stall-probability", o->stallProbability,
                  "testing: headless frames that stall and drop frames")
      ->check(CLI::Range(0.0, 1.0))
      ->group("Testing");
  run->callback([o, &selected] { selected = [o] { return runStudy(*o); }; });
}

}  // namespace

void registerStudy(Registry& r) {
  CLI::App* study = r.app.add_subcommand("study", "run and export depth-perception studies");
  study->require_subcommand(1);
  registerRun(*study, r.selected);
  struct CheckOpts {
    std::string protocol;
    int participants = 0;
  };
  auto c = std::make_shared<CheckOpts>();
  CLI::App* check = study->add_subcommand(
      "check", "validate a protocol with its data and print the plan (exit 2 on errors)");
  check->add_option("protocol", c->protocol, "protocol file (JSON)")->required();
  check
      ->add_option("--participants", c->participants,
                   "participant numbers whose orders are printed (default: one Latin square)")
      ->check(CLI::Range(1, 1000));
  check->callback(
      [c, &sel = r.selected] { sel = [c] { return runCheck(c->protocol, c->participants); }; });
  struct ExportOpts {
    std::string db, out, source;
  };
  auto e = std::make_shared<ExportOpts>();
  CLI::App* ex = study->add_subcommand("export", "export a study database (read-only) as tables");
  ex->add_option("--db", e->db, "study database")->required();
  ex->add_option("--out", e->out, "output folder")->required();
  ex->add_option("--source", e->source,
                 "human or scripted trials (default: the only source in the database)")
      ->check(CLI::IsMember({"human", "scripted"}));
  ex->callback(
      [e, &sel = r.selected] { sel = [e] { return runExport(e->db, e->out, e->source); }; });
}

}  // namespace dc::study::cli
