// depthcue study run PROTOCOL --participant ID --db FILE [--headless --script FILE |
//   --simulated --seed N] [--resume];  depthcue study export --db FILE --out DIR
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
#include "study/run/option_checks.h"
#include "study/run/study_export.h"
#include "study/run/trial_runner.h"
#include "study/run/viewer_presenter.h"
#include "volume/base/format.h"

namespace dc::study::cli {
namespace {

struct RunOpts {
  std::string protocol, participant, db, script, feedback;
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
    auto p = makeViewerPresenter(*protocol);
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
  auto summary = runSession(*store, *session, *protocol, *presenter, ro);
  if (!summary) return report(summary.error());
  if (!o.quiet) {
    std::printf("[study] session complete: %d trials run now, %d in all\n", summary->trialsRun,
                summary->trialsTotal);
  }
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
  run->add_option("--seed", o->seed, "simulated observer's seed")
      ->check(unsignedInteger())
      ->capture_default_str();
  run->add_flag("--resume", o->resume, "continue this participant's interrupted session");
  run->add_option("--feedback", o->feedback, "end-of-session comments (scripted runs)");
  run->add_flag("--quiet", o->quiet, "no progress lines");
  run->add_option("--trial-delay-ms", o->trialDelayMs, "testing: real pause before each trial")
      ->check(CLI::Range(0, 60000))
      ->group("Testing");
  run->add_option("--db-max-pages", o->dbMaxPages, "testing: cap the database (full disk)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40))
      ->group("Testing");
  run->add_option("--stall-probability", o->stallProbability,
                  "testing: headless frames that stall and drop frames")
      ->check(realIn(0, 1))
      ->group("Testing");
  run->callback([o, &selected] { selected = [o] { return runStudy(*o); }; });
}

}  // namespace

void registerStudy(Registry& r) {
  CLI::App* study = r.app.add_subcommand("study", "run and export depth-perception studies");
  study->require_subcommand(1);
  registerRun(*study, r.selected);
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
