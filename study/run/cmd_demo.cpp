// depthcue demo: the main job on the built-in phantom, headless — the phantom and its slices,
// stereo radiographs and volume renderings, the replication protocol run by simulated
// participants into DIR/study.sqlite, and the study's export (tables, ANOVAs, box plots).
// With --interactive, a person then runs the short demo protocol in the viewer's window into
// DIR/your_session.sqlite (source 'human', never mixed with the simulated trials), exported to
// DIR/your_export and compared with the simulated participants per system and cue.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/data/session.h"
#include "study/data/simulated_observer.h"
#include "study/data/study_store.h"
#include "study/data/study_summary.h"
#include "study/run/builtin_protocol.h"
#include "study/run/commands.h"
#include "study/run/dataset_features.h"
#include "study/run/demo_images.h"
#include "study/run/headless_presenter.h"
#include "study/run/protocol_resources.h"
#include "study/run/session_stop.h"
#include "study/run/study_export.h"
#include "study/run/trial_runner.h"
#include "study/run/viewer_presenter.h"
#include "viewer/gl/glfw_window_context.h"
#include "volume/base/format.h"
#include "volume/phantom.h"
#include "volume/slices.h"
#include "volume/volume_info.h"

namespace dc::study::cli {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

namespace fs = std::filesystem;

struct DemoOpts {
  std::string out = "depthcue-demo";
  std::string protocol;  // empty: the built-in replication protocol
  int size = 128;
  int participants = 6;  // one per row of the 3-cue balanced Latin square
  bool images = true;
  bool interactive = false;
  std::string participant = "you";
};

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Result<void> writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) return ioError(path, "cannot write");
  return {};
}

Result<void> phantomOutputs(const DemoOpts& o, const Phantom& ph) {
  nlohmann::json info = volumeInfo(ph.volume);
  info["features_unit"] = nlohmann::json::array();
  for (const auto& f : ph.featuresUnit) info["features_unit"].push_back({f.x, f.y, f.z});
  const std::string infoPath = (fs::path(o.out) / "phantom_info.json").string();
  if (auto w = writeText(infoPath, info.dump(2) + "\n"); !w) return w;
  const glm::ivec3 centre(o.size / 2);
  const std::string slices = (fs::path(o.out) / "phantom_slices.png").string();
  if (auto w = writeImage(slices, orthogonalSlices(ph.volume, centre, Window{-1000, 2500})); !w)
    return w;
  std::fprintf(stderr, "[demo] wrote %s and %s\n", infoPath.c_str(), slices.c_str());
  return {};
}

// Loads the protocol the demo runs; the built-in one is first written beside the database so
// that the results carry the protocol they came from.
std::expected<Protocol, ProtocolErrors> demoProtocol(const DemoOpts& o) {
  std::string path = o.protocol;
  if (path.empty()) {
    path = (fs::path(o.out) / "replication.json").string();
    if (auto w = writeText(path, std::string(builtinReplicationProtocol())); !w)
      return std::unexpected(ProtocolErrors{w.error()});
  }
  auto p = loadProtocol(path);
  if (!p) return p;
  if (auto r = resolvePhantomFeatures(*p); !r) return std::unexpected(ProtocolErrors{r.error()});
  if (auto errors = checkProtocolResources(*p); !errors.empty()) return std::unexpected(errors);
  return p;
}

// One simulated participant's whole session, with a progress line per condition.
Result<int> runParticipant(StudyStore& store, const Protocol& protocol, int k, int of) {
  const std::string id = strf("sim-%02d", k);
  SimulatedObserver observer(static_cast<std::uint64_t>(k));
  HeadlessOptions h;
  h.refreshHz = protocol.display.refreshHz;
  h.seed = static_cast<std::uint64_t>(k);
  h.stallProbability = 0.002;  // the odd dropped frame, as on a real display
  HeadlessPresenter presenter(observer, h);
  auto session =
      openSession(store, protocol, {id, presenter.source(), presenter.observer(), false});
  if (!session) return std::unexpected(session.error());
  std::string order;
  for (auto c : session->plan.cueOrder)
    order += (order.empty() ? "" : " → ") + std::string(toString(c));
  std::fprintf(stderr, "[demo] participant %d/%d %s (number %d): %zu trials, cues %s\n", k, of,
               id.c_str(), session->info.participantNumber, session->plan.trials.size(),
               order.c_str());
  RunOptions ro;
  const bool terminal = isatty(2) == 1;
  ro.committed = [terminal](const TrialProgress& p) {
    // A line that counts up on a terminal; one line per participant in a log.
    if (terminal && (p.done % 7 == 0 || p.done == p.total))
      std::fprintf(stderr, "\r[demo]   %d/%d trials committed", p.done, p.total);
    if (p.done == p.total)
      std::fprintf(stderr, terminal ? "\n" : "[demo]   %d/%d trials committed\n", p.done, p.total);
  };
  auto summary = runSession(store, *session, protocol, presenter, ro);
  if (!summary) return std::unexpected(summary.error());
  return summary->trialsRun;
}

Result<void> runStudyPart(const DemoOpts& o, const Protocol& protocol, const std::string& db) {
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);  // a fresh study
  auto store = StudyStore::open(db);
  if (!store) return std::unexpected(store.error());
  int trials = 0;
  for (int k = 1; k <= o.participants; ++k) {
    auto n = runParticipant(*store, protocol, k, o.participants);
    if (!n) return std::unexpected(n.error());
    trials += *n;
  }
  std::fprintf(stderr, "[demo] wrote %s: %d participants, %d trials (source 'scripted')\n",
               db.c_str(), o.participants, trials);
  return {};
}

Result<void> exportPart(const std::string& db, const std::string& dir) {
  auto trials = readStudyTrials(db, "");
  if (!trials) return std::unexpected(trials.error());
  if (auto e = exportStudy(*trials, dir); !e) return e;
  std::fprintf(stderr,
               "[demo] exported %zu trials to %s (trials.csv, table4/5 .md/.tex, "
               "anova.json/.txt, box plots .png/.svg)\n",
               trials->size(), dir.c_str());
  return {};
}

// The person's session in the window. A session of this ID left unfinished is resumed; a
// finished one is never overwritten.
Result<void> interactivePart(const DemoOpts& o, const std::string& simDb) {
  const std::string path = (fs::path(o.out) / "demo_protocol.json").string();
  if (auto w = writeText(path, std::string(builtinDemoProtocol())); !w) return w;
  auto protocol = loadProtocol(path);
  if (!protocol) return std::unexpected(protocol.error().front());
  if (auto r = resolvePhantomFeatures(*protocol); !r) return std::unexpected(r.error());
  if (auto errors = checkProtocolResources(*protocol); !errors.empty())
    return std::unexpected(errors.front());
  auto presenter = makeViewerPresenter(*protocol);
  if (!presenter) return std::unexpected(presenter.error());
  const std::string db = (fs::path(o.out) / "your_session.sqlite").string();
  auto store = StudyStore::open(db);
  if (!store) return std::unexpected(store.error());
  auto found = store->findSession(o.participant);
  if (!found) return std::unexpected(found.error());
  if (*found && (*found)->finishedAt) {
    return badUsage("participant \"" + o.participant + "\" has a finished session in " + db +
                    "; choose another --participant");
  }
  auto session = openSession(
      *store, *protocol,
      {o.participant, (*presenter)->source(), (*presenter)->observer(), found->has_value()});
  if (!session) return std::unexpected(session.error());
  std::fprintf(stderr,
               "[demo 6/6] your session, participant \"%s\"%s: %zu of %zu trials. Find the "
               "marked bead: mouse moves the cursor across, wheel or Up/Down moves it in depth, "
               "Enter or a click places it.\n",
               o.participant.c_str(), session->resumed ? " (resumed)" : "",
               session->remaining.size(), session->plan.trials.size());
  RunOptions ro;
  ro.committed = [](const TrialProgress& p) {
    std::fprintf(stderr, "[demo]   trial %d/%d saved: %s %s, distance %.3f, %.1f s\n", p.done,
                 p.total, std::string(toString(p.trial.system)).c_str(),
                 std::string(toString(p.trial.cue)).c_str(), p.distance, p.outcome.timeS);
  };
  installStopSignals();
  auto summary = runSession(*store, *session, *protocol, **presenter, ro);
  if (!summary) return std::unexpected(summary.error());
  if (summary->aborted) {
    return makeError(ErrorCode::kIo, "your session was ended early; every trial done is kept in " +
                                         db + ": run the same command again to continue it");
  }
  auto yours = readStudyTrials(db, "human");
  if (!yours) return std::unexpected(yours.error());
  const std::string dir = (fs::path(o.out) / "your_export").string();
  if (auto e = exportStudy(*yours, dir); !e) return e;
  auto sims = readStudyTrials(simDb, "scripted");
  if (!sims) return std::unexpected(sims.error());
  // The cells of Table 4 and 5 (practice left out), the person's beside the simulated ones.
  const StudySummary mine = summarizeTrials(*yours), theirs = summarizeTrials(*sims);
  std::fprintf(stderr, "[demo] your results (exported to %s) beside the simulated participants':\n",
               dir.c_str());
  std::fprintf(stderr, "[demo]   %-24s %10s %10s %10s %10s\n", "condition", "you dist", "sim dist",
               "you s", "sim s");
  for (const CueCell& c : mine.cells) {
    if (!c.accuracy || !c.time) continue;
    const CueCell* t = nullptr;
    for (const CueCell& o : theirs.cells)
      if (o.system == c.system && o.cue == c.cue && o.accuracy && o.time) t = &o;
    const std::string name = systemLabel(c.system) + ", " + cueLabel(c.cue);
    std::fprintf(stderr, "[demo]   %-24s %10.4f %10s %10.2f %10s\n", name.c_str(), c.accuracy->mean,
                 t ? strf("%.4f", t->accuracy->mean).c_str() : "-", c.time->mean,
                 t ? strf("%.2f", t->time->mean).c_str() : "-");
  }
  return {};
}

int runDemo(const DemoOpts& o) {
  if (o.interactive) {
    if (auto ok = checkWindowSystem(); !ok) {
      return report(badUsage("demo --interactive needs a display: " + ok.error().message +
                             "; `depthcue demo` runs headless")
                        .error());
    }
  }
  const int steps = o.interactive ? 6 : 5;
  auto refused = [](const ProtocolErrors& errors) {
    for (const Error& e : errors) report(e);
    return errors.front().exitStatus();
  };
  std::expected<Protocol, ProtocolErrors> protocol;
  // A protocol the user names is checked before anything is built or written.
  if (!o.protocol.empty()) {
    protocol = demoProtocol(o);
    if (!protocol) return refused(protocol.error());
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec)
    return report(Error{ErrorCode::kIo, "cannot create output folder: " + ec.message(), o.out});
  const auto t0 = Clock::now();
  std::fprintf(stderr, "[demo 1/%d] building the head phantom at %d^3\n", steps, o.size);
  auto ph = makeHeadPhantom({o.size, o.size, o.size});
  if (!ph) return report(ph.error());
  if (auto r = phantomOutputs(o, *ph); !r) return report(r.error());
  if (o.protocol.empty()) {
    protocol = demoProtocol(o);
    if (!protocol) return refused(protocol.error());
  }
  const SystemSpec* xray = nullptr;
  for (const auto& s : protocol->systems)
    if (s.system == StudySystem::kXray) xray = &s;
  if (o.images) {
    std::fprintf(stderr, "[demo 2/%d] stereo radiographs (LODOX DRR) [%.1f s]\n", steps, since(t0));
    if (auto r = writeXrayStereoPair(ph->volume, xray ? xray->xray : XraySettings{}, 384, o.out);
        !r)
      return report(r.error());
    std::fprintf(stderr, "[demo 3/%d] volume renderings, off-axis stereo pair [%.1f s]\n", steps,
                 since(t0));
    if (auto r = writeVolumeStereoPair(ph->volume, strf("phantom:head:%d", o.size), 384, o.out); !r)
      return report(r.error());
  }
  std::fprintf(stderr, "[demo 4/%d] %s run headless by %d simulated participants [%.1f s]\n", steps,
               protocol->name.c_str(), o.participants, since(t0));
  const std::string db = (fs::path(o.out) / "study.sqlite").string();
  if (auto r = runStudyPart(o, *protocol, db); !r) return report(r.error());
  std::fprintf(stderr, "[demo 5/%d] export, reading the database read-only [%.1f s]\n", steps,
               since(t0));
  if (auto r = exportPart(db, (fs::path(o.out) / "export").string()); !r) return report(r.error());
  if (o.interactive)
    if (auto r = interactivePart(o, db); !r) return report(r.error());
  std::fprintf(stderr, "[demo] done in %.1f s; results in %s\n", since(t0), o.out.c_str());
  return 0;
}

}  // namespace

void registerDemo(Registry& r) {
  auto o = std::make_shared<DemoOpts>();
  CLI::App* sub = r.app.add_subcommand("demo", "run the main job headless on the built-in phantom");
  sub->add_option("--out", o->out, "output folder")->capture_default_str();
  sub->add_option("--size", o->size, "phantom size N (N^3 voxels) for the pictures")
      ->check(CLI::Range(8, 1024))
      ->capture_default_str();
  sub->add_option("--participants", o->participants, "simulated participants")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->add_option("--protocol", o->protocol, "protocol file (default: the built-in replication)");
  sub->add_flag("!--no-images", o->images, "skip the radiographs and volume renderings");
  sub->add_flag("--interactive", o->interactive,
                "then run the short demo protocol yourself in the viewer's window");
  sub->add_option("--participant", o->participant, "your participant ID (--interactive)")
      ->capture_default_str();
  sub->callback([o, &sel = r.selected] { sel = [o] { return runDemo(*o); }; });
}

}  // namespace dc::study::cli
