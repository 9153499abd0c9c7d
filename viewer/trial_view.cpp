#include "viewer/trial_view.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>

#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/glfw_window_context.h"
#include "viewer/loop_scene.h"
#include "viewer/stereo_compose.h"
#include "viewer/stereo_options.h"
#include "viewer/trial_stimulus.h"
#include "viewer/xray_scene.h"
#include "volume/phantom.h"
#include "volume/volume_io.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

using Clock = std::chrono::steady_clock;

// The trial's settings as the volume scene's parameters.
VolumeSceneParams sceneParams(const TrialViewParams& t) {
  VolumeSceneParams p;
  p.display = t.display;
  p.mode = t.mode;
  p.model = t.camera;
  p.cue = t.cue;
  p.budgetDeg = t.budgetDeg;
  p.eyeWidthPx = p.eyeHeightPx = t.imageSize;
  p.motion = t.motion;
  p.render = t.render;
  return p;
}

// The trial's transfer function with the target bead's value (kPhantomTargetBeadHu, below
// air) opaque red; what it shows at or above air is unchanged.
TransferFunction withTargetColour(const TransferFunction& tf) {
  const glm::dvec3 red(1.0, 0.1, 0.08);
  std::vector<ColourPoint> colour{{kPhantomTargetBeadHu, red}, {-1100.0, red}};
  std::vector<OpacityPoint> opacity{{kPhantomTargetBeadHu, 1.0}, {-2000.0, 1.0}};
  for (const ColourPoint& c : tf.colourPoints())
    if (c.value > -1100.0) colour.push_back(c);
  for (const OpacityPoint& o : tf.opacityPoints())
    if (o.value > -2000.0) opacity.push_back(o);
  return TransferFunction(std::move(colour), std::move(opacity), tf.referenceSpacing());
}

// The highlighted target in the volume's world (mm): its radius is a fraction of the largest
// side of the volume's box, as the phantom's featureRadiiUnit.
XrayHighlight xrayHighlight(const Volume& volume, const TrialViewParams& t) {
  const auto& u = *t.highlightUnit;
  const glm::dvec3 voxel = volume.voxelFromUnit({u[0], u[1], u[2]});
  const auto box = volume.worldBounds();
  const glm::dvec3 side = box[1] - box[0];
  XrayHighlight h;
  h.centreWorld = glm::dvec3(volume.worldFromVoxel() * glm::dvec4(voxel, 1.0));
  h.radiusWorld = t.highlightRadiusUnit * std::max({side.x, side.y, side.z});
  return h;
}

// The X-ray scene of a trial: radiographs of the data set in a detector fitted to it, the pair
// at 0° and the stereo angle, the motion cue rocking over the gantry sweep.
Result<std::unique_ptr<XrayScene>> xrayScene(const Volume& volume, const TrialViewParams& t,
                                             OutputMode mode) {
  auto g = fitGeometryToVolume(volume, ScannerGeometry::statscan(), t.imageSize);
  if (!g) return std::unexpected(g.error());
  XraySceneParams p;
  p.cue = t.cue;
  p.mode = mode;
  p.thetaLeftDeg = 0;
  p.thetaRightDeg = t.xray.stereoAngleDeg;
  if (t.xray.stereoAngleAuto && needsSecondEye(p.cue)) {
    // The pair's largest parallax on this display meets the protocol's budget: the radiograph
    // is shown one image pixel per screen pixel.
    const auto b =
        ParallaxBudget::onScreen(t.budgetDeg, t.display.viewingDistanceMm, t.display.mmPerPixelX());
    auto plan = planPairForVolume(volume, *g, p.drr, p.thetaLeftDeg, b);
    if (!plan) return std::unexpected(plan.error());
    p.thetaRightDeg = plan->secondThetaDeg;
    std::fprintf(stderr, "[study] X-ray pair planned: %s\n", plan->summary().c_str());
  }
  p.rockAmplitudeDeg = 0.5 * t.xray.motionRangeDeg;
  p.rockFrames = t.xray.motionFrames;
  p.rockPeriodS = t.motion.periodS;
  if (t.xray.window) p.displayWindow = glm::dvec2((*t.xray.window)[0], (*t.xray.window)[1]);
  p.cursorRadiusPx = std::max(3.0, t.imageSize / 96.0);
  if (t.highlightUnit) p.highlight = xrayHighlight(volume, t);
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
  std::unique_ptr<Volume> highlighted;       // the volume with the trial's target drawn distinct
  std::unique_ptr<VolumeScene> volumeScene;  // owned here for the volume system's loop scene
  std::unique_ptr<LoopScene> scene;          // the trial's scene, either system
  std::optional<TrialViewParams> sceneOf;    // what `scene` was built for (title cleared)
  std::unique_ptr<RenderContext> ctx;
  std::unique_ptr<GlPresenter> presenter;
  FrameScratch scratch;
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

  // The trial's scene: the data set (loaded once), the scene of its system and cue, the window
  // sized for it, the frames precomputed and uploaded.
  [[nodiscard]] Result<void> buildScene(const TrialViewParams& p);

  // Opens the window at the trial's composed size, or resizes it for a trial of another size
  // (a window manager may refuse; the image is then letterboxed, and the log says so).
  Result<void> openWindow(const std::string& title) {
    const OutputMode mode = scene->mode();
    const glm::ivec2 eye = scene->eyeSize();
    const glm::ivec2 size = composedSize(mode, eye.x, eye.y);
    if (ctx) {
      if (!ctx->resize(size.x, size.y))
        std::fprintf(stderr, "[study] the window stays %d × %d (the trial is %d × %d): scaled\n",
                     ctx->width(), ctx->height(), size.x, size.y);
      return {};
    }
    auto c = makeWindowContext({size.x, size.y, title, mode == OutputMode::kQuadBuffer, true, true,
                                outputModeList(false)});
    if (!c) return std::unexpected(c.error());
    ctx = std::move(*c);
    InputHandlers h;
    h.mouseMove = [this](double x, double y) {
      input.mouse = {x, y};
      input.mouseMoved = true;
    };
    h.scroll = [this](double dy) { input.depthMm += 2.0 * dy; };
    h.key = [this](Key key, KeyMods) {
      if (key == Key::kUp || key == Key::kPageUp) input.depthMm += 2.0;
      if (key == Key::kDown || key == Key::kPageDown) input.depthMm -= 2.0;
      if (key == Key::kEnter || key == Key::kSpace) input.confirm = true;
    };
    h.mouseDown = [this](MouseButton button, double, double) {
      if (button == MouseButton::kLeft) input.confirm = true;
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
  TrialViewParams key = p;
  key.title.clear();
  key.instruction.clear();             // words only; a highlighted target does change the scene
  if (!(s.scene && s.sceneOf == key))  // else the same condition again: its frames are on the GPU
    if (auto ok = s.buildScene(p); !ok) return ok;
  s.sceneOf = key;
  s.started = false;
  s.frame = 0;
  s.input = {};
  s.ctx->setTitle(p.title);  // last: what the window shows from here belongs to this trial
  return {};
}

Result<void> TrialView::Impl::buildScene(const TrialViewParams& p) {
  Impl& s = *this;
  s.scene.reset();
  s.sceneOf.reset();
  s.volumeScene.reset();
  auto it = s.volumes.find(p.source);
  if (it == s.volumes.end()) {
    auto v = openVolume(p.source);
    if (!v) return std::unexpected(v.error());
    it = s.volumes.emplace(p.source, std::make_unique<Volume>(std::move(*v))).first;
  }
  s.volume = it->second.get();
  const VolumeSceneParams params = sceneParams(p);
  switch (p.system) {
    case StudySystem::kXray: {
      auto x = xrayScene(*s.volume, p, params.mode);
      if (!x) return std::unexpected(x.error());
      s.scene = makeXrayLoopScene(std::move(*x), nullptr, stderr);
      break;
    }
    case StudySystem::kVolume: {
      auto tf = resolveTransferFunction(p.transferFunction);
      if (!tf) return std::unexpected(tf.error());
      s.highlighted.reset();
      if (p.highlightUnit) {  // the target bead repainted, which the phantom's colours show red
        const auto& u = *p.highlightUnit;
        auto h = withTargetBead(*s.volume, {u[0], u[1], u[2]}, p.highlightRadiusUnit);
        if (!h) return std::unexpected(h.error());
        s.highlighted = std::make_unique<Volume>(std::move(*h));
        *tf = withTargetColour(*tf);
      }
      auto scene = VolumeScene::create(s.highlighted ? *s.highlighted : *s.volume, *tf, params);
      if (!scene) return std::unexpected(scene.error());
      s.volumeScene = std::move(*scene);
      s.scene = makeVolumeLoopScene(*s.volumeScene, stderr);
      break;
    }
  }
  if (auto ok = s.openWindow(p.title); !ok) return ok;
  return s.scene->prepare(*s.presenter);
}

Result<Clock::time_point> TrialView::present(const std::array<double, 3>& cursorUnit) {
  Impl& s = *impl_;
  if (!s.scene) return makeError(ErrorCode::kInternal, "no trial has begun");
  if (!s.ctx->pollEvents()) return makeError(ErrorCode::kIo, "the participant closed the window");
  const double t = s.started ? std::chrono::duration<double>(Clock::now() - s.first).count() : 0.0;
  s.cursor.setWorld(s.worldFromUnit(cursorUnit));
  s.frame = s.scene->frameAt(t);
  if (auto ok = drawFrame(*s.scene, *s.presenter, *s.ctx, s.frame, s.cursor, s.scratch); !ok)
    return std::unexpected(ok.error());
  if (auto ok = s.ctx->present(); !ok) return std::unexpected(ok.error());
  const auto shown = Clock::now();  // the swap returned
  if (!s.started) s.first = shown;
  s.started = true;
  return shown;
}

// The mouse puts the cursor under the pixel it points at, in the scene's own projection (the
// stereo rig, or the X-ray pixel's fan ray, keeping the depth); the wheel and keys move it in
// depth. A move the scene refuses (onto or behind the X-ray source) leaves the cursor where it
// was.
std::vector<TrialViewAction> TrialView::poll() {
  Impl& s = *impl_;
  std::vector<TrialViewAction> out;
  if (!s.scene) return out;
  const double t = std::chrono::duration<double>(Clock::now() - s.first).count();
  const bool moved = s.input.mouseMoved || s.input.depthMm != 0;
  if (s.input.mouseMoved)
    (void)pointCursorAt(*s.scene, *s.presenter, s.frame, s.input.mouse, s.cursor);
  if (s.input.depthMm != 0) (void)s.scene->moveDepth(s.frame, s.input.depthMm, s.cursor);
  if (moved) out.push_back({false, s.unitFromWorld(s.cursor.world()), t});
  if (s.input.confirm) out.push_back({true, {}, t});
  s.input = {};
  return out;
}

namespace {

// Indices of up to n of `count` frames, evenly spread, the first and the last included.
std::vector<int> spreadFrames(int count, int n) {
  std::vector<int> out;
  n = std::clamp(n, 1, std::max(count, 1));
  for (int i = 0; i < n; ++i)
    out.push_back(n == 1 ? 0 : static_cast<int>(std::lround(i * (count - 1.0) / (n - 1.0))));
  return out;
}

}  // namespace

Result<std::vector<StimulusEyes>> renderStimulusEyes(
    const TrialViewParams& p, std::span<const std::array<double, 3>> pointsUnit, int maxFrames) {
  auto volume = openVolume(p.source);
  if (!volume) return std::unexpected(volume.error());
  const VolumeSceneParams params = sceneParams(p);
  auto world = [&](const std::array<double, 3>& u) {
    const glm::dvec3 voxel = volume->voxelFromUnit({u[0], u[1], u[2]});
    return glm::dvec3(volume->worldFromVoxel() * glm::dvec4(voxel, 1.0));
  };
  std::vector<StimulusEyes> out;
  if (p.system == StudySystem::kXray) {
    auto scene = xrayScene(*volume, p, params.mode);
    if (!scene) return std::unexpected(scene.error());
    for (int i : spreadFrames((*scene)->frameCount(), maxFrames)) {
      StimulusEyes e{(*scene)->frame(i).left, (*scene)->frame(i).right, {}};
      for (const auto& u : pointsUnit) {
        auto pr = (*scene)->project(i, world(u));
        if (!pr) return std::unexpected(pr.error());
        e.pointsPx.push_back({pr->views[0].pixel, pr->views[1].pixel});
      }
      out.push_back(std::move(e));
    }
    return out;
  }
  auto tf = resolveTransferFunction(p.transferFunction);
  if (!tf) return std::unexpected(tf.error());
  std::optional<Volume> highlighted;
  if (p.highlightUnit) {
    const auto& u = *p.highlightUnit;
    auto h = withTargetBead(*volume, {u[0], u[1], u[2]}, p.highlightRadiusUnit);
    if (!h) return std::unexpected(h.error());
    highlighted = std::move(*h);
    *tf = withTargetColour(*tf);
  }
  auto scene = VolumeScene::create(highlighted ? *highlighted : *volume, *tf, params);
  if (!scene) return std::unexpected(scene.error());
  std::vector<double> angles{0.0};
  if (needsSequence(params.cue) && params.motion.kind != MotionKind::kInteractive)
    angles = sequenceAngles(params.motion);
  const bool twoEyes = (*scene)->effectiveMode() != OutputMode::kMonoLeft;
  for (int i : spreadFrames(static_cast<int>(angles.size()), maxFrames)) {
    auto f = (*scene)->renderFrame(angles[i]);
    if (!f) return std::unexpected(f.error());
    auto rig = (*scene)->rigAt(angles[i]);
    if (!rig) return std::unexpected(rig.error());
    StimulusEyes e{std::move(f->left), std::move(f->right), {}};
    for (const auto& u : pointsUnit) {
      const glm::dvec3 w = world(u);
      const glm::dvec3 l = rig->project(twoEyes ? Eye::kLeft : Eye::kCentre, w);
      const glm::dvec3 r = rig->project(Eye::kRight, w);
      e.pointsPx.push_back({glm::dvec2(l), glm::dvec2(r)});
    }
    out.push_back(std::move(e));
  }
  return out;
}

void drawRing(Image& image, const glm::dvec2& centre, double radiusPx, const glm::vec3& colour) {
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x - radiusPx - 2)));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(centre.x + radiusPx + 2)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y - radiusPx - 2)));
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(centre.y + radiusPx + 2)));
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double d = std::hypot(x + 0.5 - centre.x, y + 0.5 - centre.y);
      const float a = static_cast<float>(std::clamp(1.5 - std::abs(d - radiusPx), 0.0, 1.0));
      if (a <= 0) continue;
      for (int c = 0; c < 3; ++c)
        image.at(x, y, c) = image.at(x, y, c) * (1.0f - a) + colour[c] * a;
    }
  }
}

Result<ReferenceView> renderReferenceView(const TrialViewParams& trial,
                                          const std::array<double, 3>& targetUnit,
                                          double targetRadiusUnit) {
  TrialViewParams p = trial;
  p.cue = Cue::kMotion;  // one image, no second eye
  p.xray.motionFrames = 1;
  p.highlightUnit.reset();
  auto volume = openVolume(p.source);
  if (!volume) return std::unexpected(volume.error());
  const VolumeSceneParams params = sceneParams(p);
  const glm::dvec3 voxel = volume->voxelFromUnit({targetUnit[0], targetUnit[1], targetUnit[2]});
  const glm::dvec3 centre(volume->worldFromVoxel() * glm::dvec4(voxel, 1.0));
  const auto box = volume->worldBounds();
  const glm::dvec3 side = box[1] - box[0];
  const double radiusWorld = targetRadiusUnit * std::max({side.x, side.y, side.z});
  ReferenceView out;
  std::function<Result<glm::dvec2>(const glm::dvec3&)> project;
  std::unique_ptr<XrayScene> xray;
  std::unique_ptr<VolumeScene> vscene;
  std::optional<StereoRig> rig;
  if (p.system == StudySystem::kXray) {
    auto scene = xrayScene(*volume, p, params.mode);
    if (!scene) return std::unexpected(scene.error());
    xray = std::move(*scene);
    out.plain = xray->frame(0).left;
    project = [&](const glm::dvec3& w) -> Result<glm::dvec2> {
      auto pr = xray->project(0, w);
      if (!pr) return std::unexpected(pr.error());
      return pr->views[0].pixel;
    };
  } else {
    auto tf = resolveTransferFunction(p.transferFunction);
    if (!tf) return std::unexpected(tf.error());
    auto scene = VolumeScene::create(*volume, *tf, params);
    if (!scene) return std::unexpected(scene.error());
    vscene = std::move(*scene);
    auto f = vscene->renderFrame(0.0);
    if (!f) return std::unexpected(f.error());
    out.plain = std::move(f->left);
    auto r = vscene->rigAt(0.0);
    if (!r) return std::unexpected(r.error());
    rig = std::move(*r);
    project = [&](const glm::dvec3& w) -> Result<glm::dvec2> {
      return glm::dvec2(rig->project(Eye::kCentre, w));
    };
  }
  auto c = project(centre);
  if (!c) return std::unexpected(c.error());
  out.targetPx = *c;
  // The ring clears the target's outline (its six axis points' projections) by half again.
  double extentPx = 0;
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 q = centre;
    q[a] += radiusWorld;
    auto e = project(q);
    if (!e) return std::unexpected(e.error());
    extentPx = std::max(extentPx, glm::length(*e - *c));
  }
  out.ringRadiusPx = std::max(6.0, 1.5 * extentPx + 3.0);
  out.image = out.plain;
  drawRing(out.image, out.targetPx, out.ringRadiusPx, {0.1f, 1.0f, 0.2f});
  return out;
}

}  // namespace dc::viewer
