// depthcue study run PROTOCOL --participant ID --db FILE [--headless --script FILE |
//   --simulated --seed N] [--resume] [--station NAME];  depthcue study export --db FILE --out DIR;
// depthcue study merge --out ALL.sqlite A.sqlite B.sqlite ... [--station NAME ...];
// depthcue study check PROTOCOL [--participants N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <utility>

#include "study/data/cursor_script.h"
#include "study/data/session.h"
#include "study/data/simulated_observer.h"
#include "study/data/study_merge.h"
#include "study/data/study_store.h"
#include "study/run/commands.h"
#include "study/run/dataset_features.h"
#include "study/run/headless_presenter.h"
#include "study/run/option_checks.h"
#include "study/run/protocol_resources.h"
#include "study/run/session_stop.h"
#include "study/run/study_export.h"
#include "study/run/trial_runner.h"
#include "study/run/trial_view_params.h"
#include "study/run/viewer_presenter.h"
#include "viewer/gl/glfw_window_context.h"
#include "viewer/stereo_options.h"
#include "viewer/trial_stimulus.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"
#include "volume/volume_io.h"

namespace dc::study::cli {
namespace {

struct RunOpts {
  std::string protocol, participant, db, script, feedback, screenshots, station;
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

const char* stopName() {
  const int sig = stopSignal();
  return sig == 0 ? "Esc" : sig == 2 ? "SIGINT" : "SIGTERM";
}

int runStudy(const RunOpts& o) {
  setLoadProgress(!o.quiet);
  // From the start Ctrl+C and SIGTERM stop cleanly: before the session is opened nothing is
  // recorded; after it, the session ends after its last committed trial. (Installed later, a
  // signal during a long data check killed the process with no word.)
  installStopSignals();
  if (o.headless && o.simulated)
    return report(badUsage("use --headless --script FILE or --simulated, not both").error());
  if (o.headless && o.script.empty())
    return report(badUsage("--headless needs --script FILE").error());
  if (!o.script.empty() && !o.headless)
    return report(badUsage("--script needs --headless").error());
  if (auto ok = checkParticipantId(o.participant); !ok) return report(ok.error());
  if (!o.station.empty()) {
    if (auto ok = checkStationName(o.station, "--station"); !ok) return report(ok.error());
  }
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

  if (stopRequested()) {
    std::fprintf(stderr,
                 "depthcue: stopped (%s) before the session started; nothing was recorded\n",
                 stopName());
    return 1;
  }
  StoreOptions so;
  if (o.dbMaxPages > 0) so.maxPageCount = o.dbMaxPages;
  auto store = StudyStore::open(o.db, so);
  if (!store) return report(store.error());
  SessionRequest req{o.participant, presenter->source(), presenter->observer(), o.resume,
                     o.station};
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
  if (summary->aborted) {
    std::fprintf(
        stderr,
        "depthcue: session ended early (%s) after %d of %d trials; every committed "
        "trial is kept: continue with --resume\n",
        stopName(),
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

// What one session prepares before its first trial (participant 1's plan): the scenes (one per
// condition, or per target where the target is highlighted in the stimulus), their images, the
// reference views, the memory they hold (8-bit RGBA while not shown; a radiograph is at most
// image_size² pixels) and the time, from one image of each system made and timed here.
struct Preparation {
  int scenes = 0, images = 0;
  double bytes = 0, seconds = 0;
  double largestSceneBytes = 0;      // the one scene in float while it is made
  std::vector<std::string> timings;  // "xray: 120 ms an image, read in 30 ms"
};

Result<Preparation> preparation(const Protocol& p, const SessionPlan& plan) {
  Preparation out;
  const int volumeFrames = viewer::StereoOptions{}.frames;
  for (const SystemSpec& s : p.systems) {
    std::set<std::pair<Cue, std::string>> scenes;
    const PlannedTrial* first = nullptr;
    for (const PlannedTrial& t : plan.trials) {
      if (t.system != s.system) continue;
      if (!first) first = &t;
      scenes.insert({t.cue, p.trials.targetCue == TargetCue::kHighlight ? t.feature : ""});
    }
    if (!first) continue;
    int images = p.trials.targetCue == TargetCue::kReference ? 1 : 0;
    for (const auto& [c, feature] : scenes) {
      const int frames = !needsSequence(c)                ? 1
                         : s.system == StudySystem::kXray ? s.xray.motionFrames
                                                          : volumeFrames;
      images += frames * (needsSecondEye(c) ? 2 : 1);
      // Held: each frame's eyes and its composed picture, 8-bit RGBA; while a scene is made,
      // the same in float (16 bytes a pixel).
      const double px = static_cast<double>(s.volume.imageSize) * s.volume.imageSize;
      const double held = frames * (needsSecondEye(c) ? 3.0 : 2.0) * px;
      out.bytes += 4.0 * held;
      out.largestSceneBytes = std::max(out.largestSceneBytes, 16.0 * held);
    }
    out.scenes += static_cast<int>(scenes.size());
    out.images += images;
    if (p.trials.targetCue == TargetCue::kReference)
      out.bytes += 4.0 * s.volume.imageSize * s.volume.imageSize;
    // One stereo frame of this system's first trial, through the window's own construction.
    const DatasetSpec* ds = p.dataset(first->dataset);
    if (!ds) continue;
    PlannedTrial probe = *first;
    probe.cue = Cue::kStereo;
    TrialStimulus st{p, s, *ds, probe, p.trials.cursorStart, 1, 1};
    viewer::TrialViewParams v = trialViewParams(st);
    v.highlightUnit.reset();
    const auto t0 = std::chrono::steady_clock::now();
    volume::LoadOptions load;
    if (ds->spacingMm)
      load.spacing = glm::dvec3((*ds->spacingMm)[0], (*ds->spacingMm)[1], (*ds->spacingMm)[2]);
    auto volume = volume::openVolume(ds->source, load);
    if (!volume) return std::unexpected(volume.error());
    const auto t1 = std::chrono::steady_clock::now();
    auto eyes = viewer::renderStimulusEyes(v, {}, 1);
    if (!eyes) return std::unexpected(eyes.error());
    const auto t2 = std::chrono::steady_clock::now();
    const double readS = std::chrono::duration<double>(t1 - t0).count();
    // The probe read the data set again: an image costs what is left, shared by its two eyes.
    const double imageS =
        std::max(0.0, std::chrono::duration<double>(t2 - t1).count() - readS) / 2.0;
    out.seconds += readS + images * imageS;
    out.timings.push_back(strf("%s %.0f ms an image, data read in %.0f ms",
                               std::string(toString(s.system)).c_str(), imageS * 1e3, readS * 1e3));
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
  auto plan1 = makeSessionPlan(p, 1);
  if (!plan1) return report(plan1.error());
  auto prep = preparation(p, *plan1);
  if (!prep) return report(prep.error());
  std::printf(
      "preparation per session: %d scene(s), %d images (radiographs, renderings, reference "
      "views), about %.0f MiB held (peak while preparing about %.0f MiB more); about %.0f s on "
      "this machine (%s)\n",
      prep->scenes, prep->images, prep->bytes / (1024.0 * 1024.0),
      prep->largestSceneBytes / (1024.0 * 1024.0), prep->seconds, joined(prep->timings).c_str());
  if (p.display.stereoOutput == StereoOutput::kQuadBuffer) {
    if (!viewer::checkWindowSystem()) {
      std::printf(
          "stereo output quad_buffer: not checked (no display here; study run checks it)\n");
    } else if (auto ok = checkStereoOutput(p); !ok) {
      return report(ok.error());
    } else {
      std::printf("stereo output quad_buffer: offered by this display\n");
    }
  }
  std::printf("protocol OK\n");
  return 0;
}

int runExport(const std::string& dbPath, const std::string& outDir, const std::string& source,
              bool quiet) {
  auto trials = readStudyTrials(dbPath, source);
  if (!trials) return report(trials.error());
  auto labels = readStudyExportLabels(dbPath);
  if (!labels) return report(labels.error());
  if (auto w = exportStudy(*trials, outDir, *labels, !quiet); !w) return report(w.error());
  std::printf("[export] %zu %s trials from %s: tables, ANOVAs and box plots in %s\n",
              trials->size(), trials->empty() ? "" : trials->front().source.c_str(), dbPath.c_str(),
              outDir.c_str());
  return 0;
}

std::string countsText(const MergeCounts& c) {
  return strf("%lld sessions, %lld trials, %lld frame timings, %lld comments",
              static_cast<long long>(c.sessions), static_cast<long long>(c.trials),
              static_cast<long long>(c.frameTimings), static_cast<long long>(c.feedback));
}

int runMerge(const std::string& out, const std::vector<std::string>& inputs,
             const std::vector<std::string>& stations) {
  if (!stations.empty() && stations.size() != inputs.size()) {
    return report(badUsage(strf("--station is given %zu times for %zu inputs: once per input, "
                                "in order",
                                stations.size(), inputs.size()))
                      .error());
  }
  std::vector<MergeInput> in;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    in.push_back({inputs[i], stations.empty() ? "" : stations[i]});
  auto r = mergeStudies(in, out);
  if (!r) return report(r.error());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    std::printf("[merge] %s: %s\n", inputs[i].c_str(), countsText(r->inputs[i]).c_str());
  }
  std::printf("[merge] protocol \"%s\" (hash %s)\n", r->protocolName.c_str(),
              r->protocolHash.empty() ? "none: no sessions" : r->protocolHash.c_str());
  std::printf("[merge] %s before: %s\n", out.c_str(),
              r->outputExisted ? countsText(r->before).c_str() : "(new file)");
  std::printf("[merge] added: %s\n", countsText(r->added).c_str());
  std::printf("[merge] %s after: %s; integrity_check %s%s\n", out.c_str(),
              countsText(r->after).c_str(), r->integrity.c_str(),
              r->written ? "" : "; nothing new, the file is unchanged");
  return 0;
}

void registerMerge(CLI::App& study, Action& selected) {
  struct MergeOpts {
    std::string out;
    std::vector<std::string> inputs, stations;
  };
  auto m = std::make_shared<MergeOpts>();
  CLI::App* merge = study.add_subcommand(
      "merge", "merge the study databases of several stations into one (same protocol)");
  merge->add_option("--out", m->out, "merged database (created, or added to when it exists)")
      ->required();
  merge->add_option("inputs", m->inputs, "station databases (read-only)")->required();
  merge
      ->add_option("--station", m->stations,
                   "station names for the inputs' unnamed sessions, once per input in order")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  merge->callback(
      [m, &selected] { selected = [m] { return runMerge(m->out, m->inputs, m->stations); }; });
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
  run->add_option("--station", o->station,
                  "the station this session runs at, stored with it (1-32 letters, digits, - or "
                  "_; lets study merge keep two stations' participant IDs apart)");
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
      ->check(realIn(0, 1))
      ->group("Testing");
  run->callback([o, &selected] { selected = [o] { return runStudy(*o); }; });
}

}  // namespace

void registerStudy(Registry& r) {
  CLI::App* study = r.app.add_subcommand("study", "run and export depth-perception studies");
  study->require_subcommand(1);
  registerRun(*study, r.selected);
  registerMerge(*study, r.selected);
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
    bool quiet = false;
  };
  auto e = std::make_shared<ExportOpts>();
  CLI::App* ex = study->add_subcommand("export", "export a study database (read-only) as tables");
  ex->add_option("--db", e->db, "study database")->required();
  ex->add_option("--out", e->out, "output folder")->required();
  ex->add_option("--source", e->source,
                 "human or scripted trials (default: the only source in the database)")
      ->check(CLI::IsMember({"human", "scripted"}));
  ex->add_flag("--quiet", e->quiet, "no progress lines");
  ex->callback([e, &sel = r.selected] {
    sel = [e] { return runExport(e->db, e->out, e->source, e->quiet); };
  });
}

}  // namespace dc::study::cli
