#include "viewer/view_loop.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "viewer/gl/gl_presenter.h"
#include "viewer/loop_scene.h"
#include "viewer/stereo_compose.h"
#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

using Clock = std::chrono::steady_clock;

// One press of Left/Right turns the scene this far.
constexpr double kTurnStepDeg = 5.0;

// Mouse positions in a view script: beyond any window (16384 px at most) on either side.
constexpr double kMaxWindowPx = 65536;

OutputMode stepMode(OutputMode m, int step) {
  const auto names = outputModeNames();
  int i = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == toString(m)) i = static_cast<int>(k);
  }
  const int n = static_cast<int>(names.size());
  do {
    i = ((i + step) % n + n) % n;
  } while (names[i] == "quad-buffer");  // needs a stereo framebuffer: chosen at start only
  return *parseOutputMode(names[i]);
}

Cue nextCue(Cue c) {
  return c == Cue::kStereo ? Cue::kMotion : (c == Cue::kMotion ? Cue::kStereoMotion : Cue::kStereo);
}

struct LoopState {
  Cursor3D cursor;
  bool dirty = true;  // the mode or cue changed: precompute again
  bool paused = false;
  double pausedAt = 0;
  int frame = 0;
  glm::dvec2 mouse{-1};
  bool mouseMoved = false;
  bool confirm = false;
  bool close = false;
  double depthMm = 0;
  std::optional<Cue> cueWanted;
};

InputHandlers makeInput(LoopScene& scene, LoopState& s) {
  InputHandlers h;
  h.key = [&scene, &s](Key key, KeyMods mods) {
    if (scene.focusKey(key, mods, s.cursor)) return;
    switch (key) {
      case Key::kM:
      case Key::kN:
        scene.setMode(stepMode(scene.mode(), key == Key::kN || mods.shift ? -1 : 1));
        s.dirty = true;
        break;
      case Key::kC:
        s.cueWanted = nextCue(s.cueWanted.value_or(scene.cue()));
        s.dirty = true;
        break;
      case Key::kUp:
      case Key::kPageUp:
        s.depthMm += 2.0;
        break;
      case Key::kDown:
      case Key::kPageDown:
        s.depthMm -= 2.0;
        break;
      case Key::kEnter:
      case Key::kSpace:
        s.confirm = true;
        break;
      case Key::kBackspace:
        s.cursor.clearMarkers();
        break;
      case Key::kR:
        s.paused = !s.paused;
        break;
      case Key::kLeft:
      case Key::kRight: {
        const double deg = key == Key::kRight ? kTurnStepDeg : -kTurnStepDeg;
        if (scene.turn(mods.shift ? 0.0 : deg, mods.shift ? deg : 0.0)) s.dirty = true;
        break;
      }
      case Key::kEscape:
        s.close = true;
        break;
      default:
        break;
    }
  };
  h.mouseMove = [&s](double x, double y) {
    s.mouse = {x, y};
    s.mouseMoved = true;
  };
  h.mouseDown = [&s](MouseButton button, double, double) {
    if (button == MouseButton::kLeft) s.confirm = true;
  };
  h.scroll = [&scene, &s](double dy) {
    if (!scene.focusScroll(dy)) s.depthMm += 2.0 * dy;
  };
  return h;
}

void deliver(const InputHandlers& h, const ScriptedInput& e) {
  switch (e.kind) {
    case ScriptedInput::Kind::kKey:
      h.key(e.key, {e.shift});
      break;
    case ScriptedInput::Kind::kMouseMove:
      h.mouseMove(e.x, e.y);
      break;
    case ScriptedInput::Kind::kClick:
      h.mouseDown(MouseButton::kLeft, e.x, e.y);
      break;
    case ScriptedInput::Kind::kScroll:
      h.scroll(e.x);
      break;
  }
}

// Applies pending cursor input against the frame on screen. A move the scene refuses (onto or
// behind the X-ray source) leaves the cursor where it was.
void applyInput(LoopScene& scene, const GlPresenter& presenter, LoopState& s,
                const ViewLoopOptions& o) {
  if (s.mouseMoved) {
    if (auto ok = pointCursorAt(scene, presenter, s.frame, s.mouse, s.cursor); !ok)
      std::fprintf(o.log, "[view] cursor not moved: %s\n", ok.error().str().c_str());
    s.mouseMoved = false;
  }
  if (s.depthMm != 0) {
    if (auto ok = scene.moveDepth(s.frame, s.depthMm, s.cursor); !ok)
      std::fprintf(o.log, "[view] cursor not moved: %s\n", ok.error().str().c_str());
  }
  s.depthMm = 0;
  if (s.confirm) {
    const glm::dvec3 m = s.cursor.confirm();
    std::fprintf(o.markersOut, "{\"marker\": %zu, %s}\n", s.cursor.markers().size(),
                 markerJson(scene.marker(s.frame, m)).c_str());
    std::fflush(o.markersOut);
    s.confirm = false;
  }
}

Result<void> loop(RenderContext& ctx, LoopScene& scene, const glm::dvec3& cursorStart,
                  const ViewLoopOptions& o) {
  if (auto ok = ctx.makeCurrent(); !ok) return ok;
  auto presenter = GlPresenter::create();
  if (!presenter) return std::unexpected(presenter.error());
  LoopState s;
  s.cursor.setWorld(cursorStart);
  for (const glm::dvec3& m : o.markers) {
    s.cursor.setWorld(m);
    (void)s.cursor.confirm();
  }
  s.cursor.setWorld(cursorStart);
  const InputHandlers handlers = makeInput(scene, s);
  ctx.setInputHandlers(handlers);
  FrameScratch scratch;
  std::size_t next = 0;  // scripted events delivered so far
  const auto start = Clock::now();
  std::optional<Clock::time_point> firstShown;  // the rate is the loop's, not the precompute's
  double screenshotSeconds = 0;  // the wait for exact updates and the screenshot's writing
  int presented = 0;
  for (; !s.close; ++presented) {
    if (!ctx.pollEvents()) break;
    for (; next < o.script.size() && o.script[next].frame <= presented; ++next)
      deliver(handlers, o.script[next]);
    if (s.close) break;
    if (s.cueWanted) {
      if (auto ok = scene.setCue(*s.cueWanted); !ok) return ok;
      s.cueWanted.reset();
    }
    if (s.dirty) {
      if (auto ok = scene.prepare(*presenter); !ok) return ok;
      s.dirty = false;
      // The window title lists the keys beyond the basic ones (view --help has them all).
      std::string keys = scene.canTurn() ? "Left/Right turn, Shift+Left/Right tilt" : "";
      if (const std::string focus = scene.focusHelp(); !focus.empty())
        keys += (keys.empty() ? "" : "; ") + focus;
      if (!keys.empty()) ctx.setTitle("DepthCue view (" + keys + ")");
    }
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (!s.paused) s.pausedAt = t;
    // At the display's rate: the frame of the sequence that belongs to this moment.
    s.frame = scene.frameAt(s.pausedAt);
    applyInput(scene, *presenter, s, o);
    const bool last = o.quitAfterFrames > 0 && presented + 1 >= o.quitAfterFrames;
    // The screenshot shows the rested state: live updates finished for the cursor.
    const bool screenshot = last && !o.screenshotPath.empty();
    const auto since = [](Clock::time_point t) {
      return std::chrono::duration<double>(Clock::now() - t).count();
    };
    if (screenshot) {
      const auto t0 = Clock::now();
      if (auto ok = scene.settle(60.0); !ok) return ok;
      screenshotSeconds += since(t0);
    }
    if (auto ok = drawFrame(scene, *presenter, ctx, s.frame, s.cursor, scratch); !ok) return ok;
    if (screenshot) {
      const auto t0 = Clock::now();
      if (auto ok = writeImage(o.screenshotPath, ctx.readPixels()); !ok) return ok;
      std::fprintf(o.log, "[view] wrote %s\n", o.screenshotPath.c_str());
      screenshotSeconds += since(t0);
    }
    if (auto ok = ctx.present(); !ok) return ok;
    if (!firstShown) firstShown = Clock::now();
    if (last) {
      ++presented;
      break;
    }
  }
  // The rate leaves out the screenshot's wait for exact updates and its writing.
  const double seconds =
      firstShown
          ? std::chrono::duration<double>(Clock::now() - *firstShown).count() - screenshotSeconds
          : 0.0;
  const std::string left =
      screenshotSeconds > 0.0005
          ? strf(" (the screenshot's %.0f ms of waiting for exact updates and writing left out)",
                 1e3 * screenshotSeconds)
          : "";
  std::fprintf(o.log, "[view] presented %d frame(s): %.1f Hz after the first%s\n", presented,
               presented > 1 && seconds > 0 ? (presented - 1) / seconds : 0.0, left.c_str());
  return {};
}

}  // namespace

Result<void> runViewLoop(RenderContext& ctx, VolumeScene& scene, const ViewLoopOptions& o) {
  auto s = makeVolumeLoopScene(scene, o.log);
  const auto b = scene.boundsWorld();
  return loop(ctx, *s, (b[0] + b[1]) * 0.5, o);
}

Result<void> runViewLoop(RenderContext& ctx, LoopScene& scene, const glm::dvec3& cursorStart,
                         const ViewLoopOptions& o) {
  return loop(ctx, scene, cursorStart, o);
}

Result<void> runViewLoop(RenderContext& ctx, std::unique_ptr<XrayScene> scene,
                         const glm::dvec3& cursorStart, const XraySceneMaker& remake,
                         const ViewLoopOptions& o) {
  if (!scene) return makeError(ErrorCode::kInternal, "no X-ray scene");
  auto s = makeXrayLoopScene(std::move(scene), remake, o.log);
  return loop(ctx, *s, cursorStart, o);
}

Result<std::vector<ScriptedInput>> loadScriptedInput(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return std::unexpected(text.error());
  std::istringstream in(*text);
  static const std::map<std::string, Key> keys = {{"up", Key::kUp},
                                                  {"down", Key::kDown},
                                                  {"pageup", Key::kPageUp},
                                                  {"pagedown", Key::kPageDown},
                                                  {"enter", Key::kEnter},
                                                  {"space", Key::kSpace},
                                                  {"backspace", Key::kBackspace},
                                                  {"m", Key::kM},
                                                  {"n", Key::kN},
                                                  {"c", Key::kC},
                                                  {"r", Key::kR},
                                                  {"escape", Key::kEscape},
                                                  {"f", Key::kF},
                                                  {"i", Key::kI},
                                                  {"j", Key::kJ},
                                                  {"k", Key::kK},
                                                  {"l", Key::kL},
                                                  {"u", Key::kU},
                                                  {"o", Key::kO},
                                                  {"x", Key::kX},
                                                  {"y", Key::kY},
                                                  {"z", Key::kZ},
                                                  {"shift+x", Key::kX},
                                                  {"shift+y", Key::kY},
                                                  {"shift+z", Key::kZ},
                                                  {"minus", Key::kMinus},
                                                  {"left", Key::kLeft},
                                                  {"right", Key::kRight},
                                                  {"shift+left", Key::kLeft},
                                                  {"shift+right", Key::kRight},
                                                  {"equal", Key::kEqual}};
  std::vector<ScriptedInput> out;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    std::string what;
    ScriptedInput e;
    std::string frameText;
    if (!(ls >> frameText)) continue;  // a blank or comment line
    auto bad = [&](const std::string& why) { return badInput(path, why, lineNo); };
    long long frame = -1;
    const char* end = frameText.data() + frameText.size();
    const auto [at, ec] = std::from_chars(frameText.data(), end, frame);
    if (at == frameText.data()) return bad("expected FRAME EVENT ...");
    // The whole word: "1e300" or "1.5" is not frame 1 followed by an event "e300".
    if (ec != std::errc{} || at != end || frame < 0 || frame > 100000000)
      return bad("the frame must be a whole number in 0..1e8, not '" + frameText + "'");
    e.frame = static_cast<int>(frame);
    if (!out.empty() && e.frame < out.back().frame) return bad("frames must not decrease");
    if (!(ls >> what)) return bad("expected an event: key, move, click or scroll");
    if (what == "key") {
      std::string name;
      ls >> name;
      auto k = keys.find(name);
      if (k == keys.end()) return bad("unknown key '" + name + "'");
      e.kind = ScriptedInput::Kind::kKey;
      e.key = k->second;
      e.shift = name.starts_with("shift+");
    } else if (what == "move") {
      e.kind = ScriptedInput::Kind::kMouseMove;
      if (!(ls >> e.x >> e.y) || !(std::abs(e.x) <= kMaxWindowPx) ||
          !(std::abs(e.y) <= kMaxWindowPx))
        return bad("move needs X Y window pixels in -65536..65536");
    } else if (what == "click") {
      e.kind = ScriptedInput::Kind::kClick;
    } else if (what == "scroll") {
      e.kind = ScriptedInput::Kind::kScroll;
      if (!(ls >> e.x) || !std::isfinite(e.x) || std::abs(e.x) > 1e4)
        return bad("scroll needs DY in -1e4..1e4");
    } else {
      return bad("unknown event '" + what + "' (key, move, click, scroll)");
    }
    std::string rest;
    if (ls >> rest) return bad("unexpected '" + rest + "'");
    out.push_back(e);
  }
  return out;
}

}  // namespace dc::viewer
