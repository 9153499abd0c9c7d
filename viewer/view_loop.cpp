#include "viewer/view_loop.h"

#include <chrono>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "viewer/gl_presenter.h"
#include "viewer/stereo_compose.h"

namespace dc {
namespace {

using Clock = std::chrono::steady_clock;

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
  std::vector<SceneFrame> frames;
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
};

Result<void> precompute(VolumeScene& scene, GlPresenter& presenter, LoopState& s, std::FILE* log) {
  double ms = 0;
  auto frames = scene.precompute(&ms);
  if (!frames) return std::unexpected(frames.error());
  s.frames = std::move(*frames);
  s.dirty = false;
  std::vector<const Image*> composed;
  for (const auto& f : s.frames) {
    if (f.composedMode) composed.push_back(&f.composed);
  }
  if (composed.size() == s.frames.size()) {
    if (auto ok = presenter.cacheFrames(composed); !ok) return ok;
  }
  std::fprintf(log, "[view] mode %s, cue %s: %zu frame(s) precomputed in %.0f ms\n",
               std::string(toString(scene.params().mode)).c_str(),
               std::string(toString(scene.params().cue)).c_str(), s.frames.size(), ms);
  return {};
}

void installInput(RenderContext& ctx, VolumeScene& scene, LoopState& s) {
  InputHandlers h;
  h.key = [&scene, &s](int key, int mods) {
    switch (key) {
      case GLFW_KEY_M:
      case GLFW_KEY_N:
        scene.setMode(
            stepMode(scene.params().mode, key == GLFW_KEY_N || (mods & GLFW_MOD_SHIFT) ? -1 : 1));
        s.dirty = true;
        break;
      case GLFW_KEY_C:
        scene.setCue(nextCue(scene.params().cue));
        s.dirty = true;
        break;
      case GLFW_KEY_UP:
      case GLFW_KEY_PAGE_UP:
        s.depthMm += 2.0;
        break;
      case GLFW_KEY_DOWN:
      case GLFW_KEY_PAGE_DOWN:
        s.depthMm -= 2.0;
        break;
      case GLFW_KEY_ENTER:
      case GLFW_KEY_SPACE:
        s.confirm = true;
        break;
      case GLFW_KEY_BACKSPACE:
        s.cursor.clearMarkers();
        break;
      case GLFW_KEY_R:
        s.paused = !s.paused;
        break;
      case GLFW_KEY_ESCAPE:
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
  h.mouseDown = [&s](int button, double, double) {
    if (button == GLFW_MOUSE_BUTTON_LEFT) s.confirm = true;
  };
  h.scroll = [&s](double dy) { s.depthMm += 2.0 * dy; };
  ctx.setInputHandlers(std::move(h));
}

// Applies pending cursor input against the rig of the frame on screen.
Result<void> applyInput(const VolumeScene& scene, const GlPresenter& presenter, LoopState& s,
                        const SceneFrame& f, std::FILE* markersOut) {
  if (!s.mouseMoved && s.depthMm == 0 && !s.confirm) return {};
  auto rig = scene.rigAt(f.spinDeg);
  if (!rig) return std::unexpected(rig.error());
  const EyeViewport& v = scene.viewport();
  const OutputMode mode = scene.effectiveMode();
  if (s.mouseMoved) {
    const glm::ivec2 size = composedSize(mode, v.widthPx, v.heightPx);
    const glm::dvec2 px = presenter.imageFromWindow(s.mouse, size);
    if (auto hit = eyePixelFromComposed(mode, v.widthPx, v.heightPx, px)) {
      const bool centre = hit->bothEyes || !needsSecondEye(scene.params().cue);
      s.cursor.moveToPixel(*rig, centre ? Eye::kCentre : hit->eye, hit->pixel);
    }
    s.mouseMoved = false;
  }
  if (s.depthMm != 0) s.cursor.moveDepth(*rig, s.depthMm);
  s.depthMm = 0;
  if (s.confirm) {
    const glm::dvec3 m = s.cursor.confirm();
    std::fprintf(markersOut, "{\"marker\": %zu, \"world\": [%.4f, %.4f, %.4f]}\n",
                 s.cursor.markers().size(), m.x, m.y, m.z);
    std::fflush(markersOut);
    s.confirm = false;
  }
  return {};
}

}  // namespace

Result<void> runViewLoop(RenderContext& ctx, VolumeScene& scene, const ViewLoopOptions& o) {
  if (auto ok = ctx.makeCurrent(); !ok) return ok;
  auto presenter = GlPresenter::create();
  if (!presenter) return std::unexpected(presenter.error());
  LoopState s;
  const auto b = scene.boundsWorld();
  s.cursor.setWorld((b[0] + b[1]) * 0.5);
  installInput(ctx, scene, s);
  Image left, right;
  std::vector<ImagePatch> patches;
  const auto start = Clock::now();
  for (int presented = 0; !s.close; ++presented) {
    if (!ctx.pollEvents()) break;
    if (s.dirty) {
      if (auto ok = precompute(scene, *presenter, s, o.log); !ok) return ok;
    }
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (!s.paused) s.pausedAt = t;
    // At the display's rate: the frame of the sequence that belongs to this moment.
    const MotionParams& m = scene.params().motion;
    s.frame = s.frames.size() > 1 ? frameAt(m, s.pausedAt) % static_cast<int>(s.frames.size()) : 0;
    const SceneFrame& f = s.frames[s.frame];
    if (auto ok = applyInput(scene, *presenter, s, f, o.markersOut); !ok) return ok;
    if (scene.effectiveMode() == OutputMode::kQuadBuffer && ctx.hasQuadBuffer()) {
      if (auto ok = scene.presentEyes(f, s.cursor, left, right); !ok) return ok;
      auto ok = presenter->drawQuadBuffer(left, right, ctx.width(), ctx.height());
      if (!ok) return ok;
    } else {
      // The frame is on the GPU already: only the cursor's window goes up.
      if (auto ok = scene.presentPatches(f, s.cursor, patches); !ok) return ok;
      auto ok = presenter->drawCached(s.frame, patches, ctx.width(), ctx.height());
      if (!ok) return ok;
    }
    const bool last = o.quitAfterFrames > 0 && presented + 1 >= o.quitAfterFrames;
    if (last && !o.screenshotPath.empty()) {
      if (auto ok = writeImage(o.screenshotPath, ctx.readPixels()); !ok) return ok;
      std::fprintf(o.log, "[view] wrote %s\n", o.screenshotPath.c_str());
    }
    if (auto ok = ctx.present(); !ok) return ok;
    if (last) break;
  }
  return {};
}

}  // namespace dc
