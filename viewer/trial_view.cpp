#include "viewer/trial_view.h"

#include <cstdio>
#include <map>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "viewer/gl_presenter.h"
#include "viewer/glfw_window_context.h"
#include "viewer/stereo_compose.h"
#include "viewer/stereo_options.h"
#include "viewer/xray_scene.h"
#include "volume/volume_io.h"

namespace dc {
namespace {

using Clock = std::chrono::steady_clock;

std::string dashed(std::string s) {
  for (char& c : s) c = c == '_' ? '-' : c;
  return s;
}

// The protocol's display block and volume settings as the viewer's scene parameters.
Result<VolumeSceneParams> sceneParams(const TrialViewParams& t) {
  StereoOptions o;
  o.mode = t.stereoOutput == "anaglyph"     ? "anaglyph-dubois"
           : t.stereoOutput == "interlaced" ? "row-interlaced"
                                            : dashed(t.stereoOutput);
  o.camera = dashed(t.stereoCamera);
  o.cue = t.cue;
  o.budgetDeg = t.budgetDeg;
  o.size = t.imageSize;
  o.amplitudeDeg = t.amplitudeDeg;
  o.periodS = t.periodS;
  auto params = sceneParamsFromOptions(o);
  if (!params) return params;
  params->display = StereoDisplay{"protocol", t.screenWidthMm, t.screenHeightMm,
                                  t.widthPx,  t.heightPx,      t.viewingDistanceMm,
                                  63.0,       params->mode};
  const std::string mode = t.compositing == "wap" ? "additive" : t.compositing;
  if (auto m = parseCompositeMode(mode)) params->render.mode = *m;
  return params;
}

Result<TransferFunction> trialTransferFunction(const TrialViewParams& t) {
  if (t.source.rfind("phantom:", 0) == 0) return TransferFunction::preset("phantom-beads");
  const std::string& n = t.transferFunction;
  if (n == "bone" || n == "soft-tissue" || n == "skin") return TransferFunction::preset("ct-" + n);
  return resolveTransferFunction(n);
}

// The X-ray scene of a trial: radiographs of the data set in a detector fitted to it, the pair
// at 0° and the stereo angle, the motion cue rocking over the gantry sweep.
Result<std::unique_ptr<XrayScene>> xrayScene(const Volume& volume, const TrialViewParams& t,
                                             OutputMode mode) {
  auto g = fitGeometryToVolume(volume, ScannerGeometry::statscan(), t.imageSize);
  if (!g) return std::unexpected(g.error());
  XraySceneParams p;
  auto cue = parseCueCondition(t.cue);
  if (!cue) return badUsage("unknown cue '" + t.cue + "'");
  p.cue = *cue;
  p.mode = mode;
  p.thetaLeftDeg = 0;
  p.thetaRightDeg = t.xrayStereoAngleDeg;
  p.rockAmplitudeDeg = 0.5 * t.xrayMotionRangeDeg;
  p.rockFrames = t.xrayMotionFrames;
  p.rockPeriodS = t.periodS;
  p.cursorRadiusPx = std::max(3.0, t.imageSize / 96.0);
  return XrayScene::fromVolume(volume, *g, p);
}

struct Input {
  glm::dvec2 mouse{0};
  bool mouseMoved = false;
  double depthMm = 0;
  bool confirm = false;
};

}  // namespace

struct TrialView::Impl {
  std::map<std::string, std::unique_ptr<Volume>> volumes;
  const Volume* volume = nullptr;
  std::unique_ptr<VolumeScene> scene;
  std::unique_ptr<XrayScene> xray;  // set for X-ray trials (then scene is null)
  std::vector<SceneFrame> frames;
  std::unique_ptr<RenderContext> ctx;
  std::unique_ptr<GlPresenter> presenter;
  std::vector<ImagePatch> patches;
  Cursor3D cursor;
  Input input;
  Clock::time_point first;
  bool started = false;
  int frame = 0;

  glm::dvec3 worldFromUnit(const std::array<double, 3>& u) const {
    const glm::dvec3 voxel = volume->voxelFromUnit({u[0], u[1], u[2]});
    return glm::dvec3(volume->worldFromVoxel() * glm::dvec4(voxel, 1.0));
  }
  std::array<double, 3> unitFromWorld(const glm::dvec3& w) const {
    const glm::dvec3 voxel(glm::inverse(volume->worldFromVoxel()) * glm::dvec4(w, 1.0));
    const glm::dvec3 u = volume->unitFromVoxel(voxel);
    return {u.x, u.y, u.z};
  }

  // The eye size and the mode shown, for either scene.
  glm::ivec2 eyeSize() const {
    if (xray) return {xray->eyeWidth(), xray->eyeHeight()};
    return {scene->viewport().widthPx, scene->viewport().heightPx};
  }
  OutputMode shownMode() const { return xray ? xray->effectiveMode() : scene->effectiveMode(); }

  [[nodiscard]] Result<void> beginXray(const TrialViewParams& p, OutputMode mode);
  [[nodiscard]] std::vector<TrialViewAction> pollXray();

  // Opens the window at the trial's composed size, or resizes it for a trial of another size
  // (a window manager may refuse; the image is then letterboxed, and the log says so).
  Result<void> openWindow(const std::string& title) {
    const OutputMode mode = xray ? xray->params().mode : scene->params().mode;
    const glm::ivec2 size = composedSize(mode, eyeSize().x, eyeSize().y);
    if (ctx) {
      if (!ctx->resize(size.x, size.y))
        std::fprintf(stderr, "[study] the window stays %d × %d (the trial is %d × %d): scaled\n",
                     ctx->width(), ctx->height(), size.x, size.y);
      return {};
    }
    auto c =
        makeWindowContext({size.x, size.y, title, mode == OutputMode::kQuadBuffer, true, true});
    if (!c) return std::unexpected(c.error());
    ctx = std::move(*c);
    InputHandlers h;
    h.mouseMove = [this](double x, double y) {
      input.mouse = {x, y};
      input.mouseMoved = true;
    };
    h.scroll = [this](double dy) { input.depthMm += 2.0 * dy; };
    h.key = [this](int key, int) {
      if (key == GLFW_KEY_UP || key == GLFW_KEY_PAGE_UP) input.depthMm += 2.0;
      if (key == GLFW_KEY_DOWN || key == GLFW_KEY_PAGE_DOWN) input.depthMm -= 2.0;
      if (key == GLFW_KEY_ENTER || key == GLFW_KEY_SPACE) input.confirm = true;
    };
    h.mouseDown = [this](int button, double, double) {
      if (button == GLFW_MOUSE_BUTTON_LEFT) input.confirm = true;
    };
    ctx->setInputHandlers(std::move(h));
    auto p = GlPresenter::create();
    if (!p) return std::unexpected(p.error());
    presenter = std::make_unique<GlPresenter>(std::move(*p));
    return {};
  }
};

TrialView::TrialView() : impl_(std::make_unique<Impl>()) {}
TrialView::~TrialView() = default;

Result<void> TrialView::begin(const TrialViewParams& p) {
  Impl& s = *impl_;
  auto it = s.volumes.find(p.source);
  if (it == s.volumes.end()) {
    auto v = openVolume(p.source);
    if (!v) return std::unexpected(v.error());
    it = s.volumes.emplace(p.source, std::make_unique<Volume>(std::move(*v))).first;
  }
  s.volume = it->second.get();
  auto params = sceneParams(p);
  if (!params) return std::unexpected(params.error());
  if (p.system == "xray") return s.beginXray(p, params->mode);
  if (p.system != "volume") return badUsage("unknown system '" + p.system + "'");
  s.xray.reset();
  auto tf = trialTransferFunction(p);
  if (!tf) return std::unexpected(tf.error());
  auto scene = VolumeScene::create(*s.volume, *tf, *params);
  if (!scene) return std::unexpected(scene.error());
  s.scene = std::move(*scene);
  if (auto ok = s.openWindow(p.title); !ok) return ok;
  auto frames = s.scene->precompute();
  if (!frames) return std::unexpected(frames.error());
  s.frames = std::move(*frames);
  std::vector<const Image*> composed;
  for (const auto& f : s.frames) composed.push_back(&f.composed);
  if (auto ok = s.presenter->cacheFrames(composed); !ok) return ok;
  s.started = false;
  s.input = {};
  s.ctx->setTitle(p.title);  // last: what the window shows from here belongs to this trial
  return {};
}

Result<void> TrialView::Impl::beginXray(const TrialViewParams& p, OutputMode mode) {
  Impl& s = *this;
  if (mode == OutputMode::kQuadBuffer)
    return badUsage("the X-ray scene is shown in composed modes; quad_buffer is not supported");
  auto x = xrayScene(*s.volume, p, mode);
  if (!x) return std::unexpected(x.error());
  s.scene.reset();
  s.frames.clear();
  s.xray = std::move(*x);
  if (auto ok = s.openWindow(p.title); !ok) return ok;
  auto composed = s.xray->composedFrames();
  if (!composed) return std::unexpected(composed.error());
  std::vector<const Image*> ptrs;
  for (const auto& f : *composed) ptrs.push_back(&f);
  if (auto ok = s.presenter->cacheFrames(ptrs); !ok) return ok;
  s.started = false;
  s.input = {};
  s.ctx->setTitle(p.title);
  return {};
}

Result<Clock::time_point> TrialView::present(const std::array<double, 3>& cursorUnit) {
  Impl& s = *impl_;
  if (!s.scene && !s.xray) return makeError(ErrorCode::kInternal, "no trial has begun");
  if (!s.ctx->pollEvents()) return makeError(ErrorCode::kIo, "the participant closed the window");
  const double t = s.started ? std::chrono::duration<double>(Clock::now() - s.first).count() : 0.0;
  s.cursor.setWorld(s.worldFromUnit(cursorUnit));
  if (s.xray) {
    s.frame = s.xray->frameAt(t);
    if (auto ok = s.xray->presentPatches(s.frame, s.cursor, s.patches); !ok)
      return std::unexpected(ok.error());
  } else {
    s.frame = s.frames.size() > 1 ? frameAt(s.scene->params().motion, t) : 0;
    if (auto ok = s.scene->presentPatches(s.frames[s.frame], s.cursor, s.patches); !ok)
      return std::unexpected(ok.error());
  }
  if (auto ok = s.presenter->drawCached(s.frame, s.patches, s.ctx->width(), s.ctx->height()); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = s.ctx->present(); !ok) return std::unexpected(ok.error());
  const auto shown = Clock::now();  // the swap returned
  if (!s.started) s.first = shown;
  s.started = true;
  return shown;
}

std::vector<TrialViewAction> TrialView::poll() {
  Impl& s = *impl_;
  std::vector<TrialViewAction> out;
  if (s.xray) return s.pollXray();
  if (!s.scene) return out;
  auto rig = s.scene->rigAt(s.frames[s.frame].spinDeg);
  if (!rig) return out;
  const double t = std::chrono::duration<double>(Clock::now() - s.first).count();
  const bool moved = s.input.mouseMoved || s.input.depthMm != 0;
  if (s.input.mouseMoved) {
    const EyeViewport& v = s.scene->viewport();
    const OutputMode mode = s.scene->effectiveMode();
    const glm::ivec2 size = composedSize(mode, v.widthPx, v.heightPx);
    const glm::dvec2 px = s.presenter->imageFromWindow(s.input.mouse, size);
    if (auto hit = eyePixelFromComposed(mode, v.widthPx, v.heightPx, px)) {
      const bool centre = hit->bothEyes || !needsSecondEye(s.scene->params().cue);
      s.cursor.moveToPixel(*rig, centre ? Eye::kCentre : hit->eye, hit->pixel);
    }
  }
  if (s.input.depthMm != 0) s.cursor.moveDepth(*rig, s.input.depthMm);
  if (moved) out.push_back({false, s.unitFromWorld(s.cursor.world()), t});
  if (s.input.confirm) out.push_back({true, {}, t});
  s.input = {};
  return out;
}

// X-ray input: the mouse puts the cursor on the fan ray of the pixel under it (in the eye it
// lands in), the wheel and keys move it along that ray: depth shows only as disparity.
std::vector<TrialViewAction> TrialView::Impl::pollXray() {
  Impl& s = *this;
  std::vector<TrialViewAction> out;
  const double t = std::chrono::duration<double>(Clock::now() - s.first).count();
  const bool moved = s.input.mouseMoved || s.input.depthMm != 0;
  bool ok = true;
  if (s.input.mouseMoved) {
    const glm::ivec2 eye = s.eyeSize();
    const OutputMode mode = s.shownMode();
    const glm::dvec2 px =
        s.presenter->imageFromWindow(s.input.mouse, composedSize(mode, eye.x, eye.y));
    if (auto hit = eyePixelFromComposed(mode, eye.x, eye.y, px)) {
      const bool right = !hit->bothEyes && hit->eye == Eye::kRight;
      ok = s.xray->moveCursorToPixel(s.frame, hit->pixel, s.cursor, right).has_value();
    }
  }
  if (s.input.depthMm != 0)
    ok = s.xray->moveCursorDepth(s.frame, s.input.depthMm, s.cursor).has_value() && ok;
  (void)ok;  // a move onto or behind the source is refused and the cursor stays
  if (moved) out.push_back({false, s.unitFromWorld(s.cursor.world()), t});
  if (s.input.confirm) out.push_back({true, {}, t});
  s.input = {};
  return out;
}

}  // namespace dc
