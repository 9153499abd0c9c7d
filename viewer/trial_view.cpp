#include "viewer/trial_view.h"

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <utility>

#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/gl_renderer_info.h"
#include "viewer/gl/glfw_window_context.h"
#include "viewer/loop_scene.h"
#include "viewer/stack_loop_scene.h"
#include "viewer/stereo_compose.h"
#include "viewer/stereo_options.h"
#include "viewer/trial_stimulus.h"
#include "viewer/xray_scene.h"
#include "volume/base/format.h"
#include "volume/phantom.h"
#include "volume/volume_io.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

using Clock = std::chrono::steady_clock;

// The trial's data set with its "spacing".
Result<Volume> openTrialVolume(const TrialViewParams& t) {
  LoadOptions o;
  if (t.spacingMm) o.spacing = glm::dvec3((*t.spacingMm)[0], (*t.spacingMm)[1], (*t.spacingMm)[2]);
  auto v = openVolume(t.source, o);
  if (v && !t.orientation.empty()) {
    auto axes = parseVoxelOrientation(t.orientation, "orientation");
    if (!axes) return std::unexpected(axes.error());
    setVoxelOrientation(*v, *axes);
  }
  return v;
}

// The trial's second volume (dual, visibility) where its technique reads one, else null; the
// scene parameters point at it.
Result<std::unique_ptr<Volume>> secondTrialVolume(const TrialViewParams& t, const Volume& first,
                                                  VolumeSceneParams& params) {
  if (t.secondSource.empty() || t.system != StudySystem::kVolume) return nullptr;
  auto v = openSecondVolume(t.secondSource, first);
  if (!v) return std::unexpected(v.error());
  auto out = std::make_unique<Volume>(std::move(*v));
  params.second = {out.get(), t.secondSource, t.source, std::nullopt};
  return out;
}

// The techniques whose focus follows the cursor, updated live.
bool follows(Technique t) {
  return t == Technique::kRegion || t == Technique::kProbe || t == Technique::kDual;
}

// The first stimulus frame waits at most this long for the live focus at the cursor.
constexpr double kFirstFocusWaitS = 10.0;

// The trial's settings as the volume scene's parameters.
VolumeSceneParams sceneParams(const TrialViewParams& t, const Volume& volume) {
  VolumeSceneParams p;
  if (t.view) p.viewFromWorld = viewFromWorld(volume, *t.view);
  p.display = t.display;
  p.mode = t.mode;
  p.model = t.camera;
  p.cue = t.cue;
  p.budgetDeg = t.budgetDeg;
  p.eyeWidthPx = p.eyeHeightPx = t.imageSize;
  p.motion = t.motion;
  p.render = t.render;
  p.technique = t.technique;
  // The protocol's region follows the participant's cursor (seed 000), at its partial storage.
  p.regionFollowsCursor = true;
  p.regionPartialStorage = t.technique.partialStorage;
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
  auto att = parseAttenuation(t.xray.attenuation, "the protocol's attenuation");
  if (!att) return std::unexpected(att.error());
  p.drr.attenuation = *att;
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
  auto scene = XrayScene::fromVolume(volume, *g, p);
  if (scene && (*scene)->degenerateWindow())
    std::fprintf(stderr,
                 "[study] warning: the radiographs are one grey (no contrast in the object; "
                 "check the attenuation setting)\n");
  return scene;
}

struct Input {
  glm::dvec2 mouse{0};
  bool mouseMoved = false;
  double depthMm = 0;
  bool confirm = false;
  bool enter = false;  // the Enter key itself (a text box ends on it, not on Space)
  bool escape = false;
  int otherKeys = 0;  // keys that are neither Enter nor Esc (screens: "any other key")
  std::string typed;  // characters, for a text box
  int backspaces = 0;
  bool reference = false;  // R
  // Keys and wheel steps that may place a followed region or probe (viewer/focus_keys.h),
  // applied by poll() once the trial's first frame is shown.
  std::vector<std::pair<Key, KeyMods>> keys;
  std::vector<double> scrolls;
};

// The parameters a scene depends on: the window title does not.
TrialViewParams sceneKey(TrialViewParams p) {
  p.title.clear();
  p.instruction.clear();    // words only; a highlighted target does change the scene
  p.referenceUnit.reset();  // the reference view is drawn apart from the stimulus
  p.referenceRadiusUnit = 0;
  return p;
}

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kilobytes on Linux
}

void appendUtf8(std::string& s, unsigned c) {
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (c >> 18));
    s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
}

void popUtf8(std::string& s) {
  while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80) s.pop_back();
  if (!s.empty()) s.pop_back();
}

// What the font can draw of UTF-8 text: other characters as '?'.
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s)
    if (c < 0x80)
      out += static_cast<char>(c);
    else if ((c & 0xC0) != 0x80)
      out += '?';
  return out;
}

// A scene made for one condition, kept for the session.
struct Prepared {
  TrialViewParams key;
  const Volume* volume = nullptr;
  std::unique_ptr<Volume> highlighted;       // the volume with the trial's target drawn distinct
  std::unique_ptr<Volume> second;            // dual's other modality, visibility's functional one
  std::unique_ptr<VolumeScene> volumeScene;  // owned here for the volume system's loop scene
  TransferFunction tf;                       // the volume scene's (the texture stack's too)
  std::unique_ptr<LoopScene> scene;
  std::string renderer;  // "raycast" or "stack" (volume system), "" (X-ray)
};

}  // namespace

struct TrialView::Impl {
  std::map<std::string, std::unique_ptr<Volume>> volumes;
  std::vector<std::unique_ptr<Prepared>> prepared;  // every condition made so far
  Prepared* current = nullptr;                      // the one on the GPU
  const Volume* volume = nullptr;
  LoopScene* scene = nullptr;  // the trial's scene, either system
  std::optional<TrialWindowOptions> windowOptions;
  // Reference views' renderers, one per ReferenceRenderer::key, and the current trial's.
  std::vector<std::pair<TrialViewParams, std::unique_ptr<ReferenceRenderer>>> references;
  std::optional<TrialViewParams> currentTrial;
  std::function<bool()> stop;
  std::string label;
  std::string shotDir;
  int trialsBegun = 0;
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

  // Makes the scene of one condition: the data set (loaded once), the scene of its system and
  // cue, the frames precomputed and uploaded; it becomes the current scene.
  [[nodiscard]] Result<void> buildScene(const TrialViewParams& p);
  // The volume condition's renderer (the window's GL decides auto): the live texture stack
  // replaces prep's precomputing loop scene when chosen.
  [[nodiscard]] Result<void> chooseRenderer(const TrialViewParams& p, Prepared& prep);
  // Makes `prep` the scene on the GPU; the one shown before keeps its frames compactly.
  [[nodiscard]] Result<void> activate(Prepared& prep);
  // The reference renderer for a trial's settings, made (and kept) on first use.
  [[nodiscard]] Result<const ReferenceRenderer*> reference(const TrialViewParams& p);
  [[nodiscard]] Result<const Volume*> loadVolume(const TrialViewParams& p);

  Input takeInput() { return std::exchange(input, Input{}); }
  // Handles pending events and forgets them: nothing that arrived before now is an answer.
  bool dropPendingInput() {
    const bool open = ctx->pollEvents();
    input = {};
    return open;
  }

  // Opens the window at the trial's composed size (or as the session's options say), or
  // resizes it for a trial of another size (a window manager may refuse; the image is then
  // letterboxed, and the log says so).
  Result<void> openWindow(const std::string& title, glm::ivec2 size) {
    if (ctx) {
      if (windowOptions && (windowOptions->fullscreen || windowOptions->sizePx)) return {};
      if (!ctx->resize(size.x, size.y))
        std::fprintf(stderr, "[study] the window stays %d × %d (the trial is %d × %d): scaled\n",
                     ctx->width(), ctx->height(), size.x, size.y);
      return {};
    }
    WindowOptions w;
    w.width = size.x;
    w.height = size.y;
    w.title = title;
    if (scene) w.quadBuffer = scene->mode() == OutputMode::kQuadBuffer;
    if (windowOptions) {
      w.monitor = windowOptions->monitor;
      w.fullscreen = windowOptions->fullscreen;
      if (windowOptions->sizePx) {
        w.width = (*windowOptions->sizePx)[0];
        w.height = (*windowOptions->sizePx)[1];
      }
    }
    w.otherModes = outputModeList(false);
    auto c = makeWindowContext(w);
    if (!c) return std::unexpected(c.error());
    ctx = std::move(*c);
    InputHandlers h;
    h.mouseMove = [this](double x, double y) {
      input.mouse = {x, y};
      input.mouseMoved = true;
    };
    h.scroll = [this](double dy) { input.scrolls.push_back(dy); };
    h.key = [this](Key key, KeyMods mods) {
      input.keys.emplace_back(key, mods);
      if (key == Key::kUp || key == Key::kPageUp) input.depthMm += 2.0;
      if (key == Key::kDown || key == Key::kPageDown) input.depthMm -= 2.0;
      input.enter = input.enter || key == Key::kEnter;
      if (key == Key::kEnter || key == Key::kSpace)
        input.confirm = true;
      else if (key == Key::kEscape)
        input.escape = true;
      else if (key == Key::kBackspace)
        ++input.backspaces;
      else if (key == Key::kR) {
        input.reference = true;
        ++input.otherKeys;
      } else
        ++input.otherKeys;
    };
    h.text = [this](unsigned c) { appendUtf8(input.typed, c); };
    h.mouseDown = [this](MouseButton button, double, double) {
      if (button == MouseButton::kLeft) input.confirm = true;
    };
    ctx->setInputHandlers(std::move(h));
    auto p = GlPresenter::create();
    if (!p) return std::unexpected(p.error());
    presenter = std::make_unique<GlPresenter>(std::move(*p));
    setPhysicalScale();
    return {};
  }

  // An image pixel covers the display profile's pixel pitch on this monitor, where the monitor
  // says its physical size; else one image pixel per screen pixel.
  void setPhysicalScale() {
    if (!windowOptions || windowOptions->profileWidthMm <= 0 || windowOptions->profileWidthPx <= 0)
      return;
    double scale = 1.0;
    auto m = monitorInfo(windowOptions->monitor);
    if (m && m->widthMm > 0 && m->widthPx > 0) {
      const double screenPxPerMm = m->widthPx / static_cast<double>(m->widthMm);
      const double profilePxPerMm = windowOptions->profileWidthPx / windowOptions->profileWidthMm;
      scale = screenPxPerMm / profilePxPerMm;
    }
    presenter->setFixedScale(scale);
    std::fprintf(stderr,
                 "[study] stimulus at the display profile's size: 1 image pixel = %.3f screen "
                 "pixels (monitor %d: %d × %d px, %d × %d mm)\n",
                 scale, windowOptions->monitor, m ? m->widthPx : 0, m ? m->heightPx : 0,
                 m ? m->widthMm : 0, m ? m->heightMm : 0);
  }

  // The label beside the stimulus: centred above the image where there is room, else over its
  // top; smaller where a long one would not fit the window. The keys that place a followed
  // region or probe, when the trial's technique has them, go below the image likewise.
  Result<void> drawLabel() {
    const glm::dvec4 r = presenter->imageRect();
    const auto place = [&](const std::string& text, bool above) -> Result<void> {
      const int fitScale = (ctx->width() - 8) / std::max(1, textWidthPx(text, 1) + 4);
      const int scale = std::clamp(std::min(ctx->height() / 300, fitScale), 1, 4);
      const Image l = textLabel(text, scale);
      const int x = std::clamp(static_cast<int>(r.x + r.z / 2) - l.width / 2, 0,
                               std::max(0, ctx->width() - l.width));
      const int y = above ? std::max(0, static_cast<int>(r.y) - l.height - 4)
                          : std::clamp(static_cast<int>(r.y + r.w) + 4, 0,
                                       std::max(0, ctx->height() - l.height));
      return presenter->drawOverlay(l, x, y, ctx->height());
    };
    if (!label.empty())
      if (auto ok = place(label, true); !ok) return ok;
    if (const std::string keys = scene ? scene->focusHelp() : ""; !keys.empty())
      return place(keys, false);
    return {};
  }

  // The frame drawn so far, as shotDir/kind.png, once per kind (before the swap).
  void screenshot(const std::string& kind) {
    if (shotDir.empty()) return;
    const std::string path = shotDir + "/" + kind + ".png";
    if (!shotsTaken.insert(kind).second) return;
    if (auto ok = writeImage(path, ctx->readPixels()); !ok)
      std::fprintf(stderr, "[study] screenshot: %s\n", ok.error().message.c_str());
  }
  std::set<std::string> shotsTaken;

  Result<void> drawScreen(const ScreenText& t) {
    const Image im = composeScreen(t, ctx->width(), ctx->height());
    if (auto ok = presenter->draw(im, ctx->width(), ctx->height()); !ok) return ok;
    std::string kind = t.shotName;
    if (kind.empty())
      for (char c : t.heading.substr(0, t.heading.find_first_of(".:!?")))
        kind +=
            std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '-';
    screenshot(kind);
    return ctx->present();
  }
};

TrialView::TrialView() : impl_(std::make_unique<Impl>()) {}
TrialView::~TrialView() = default;

void TrialView::setStopCheck(std::function<bool()> stop) {
  impl_->stop = std::move(stop);
}
void TrialView::setLabel(const std::string& text) {
  impl_->label = text;
}
void TrialView::setScreenshotDir(const std::string& dir) {
  impl_->shotDir = dir;
}
void TrialView::setTitle(const std::string& title) {
  if (impl_->ctx) impl_->ctx->setTitle(title);
}

Result<void> TrialView::open(const TrialWindowOptions& o) {
  Impl& s = *impl_;
  s.windowOptions = o;
  const int w = o.sizePx ? (*o.sizePx)[0] : 1024, h = o.sizePx ? (*o.sizePx)[1] : 640;
  return s.openWindow(o.title, {w, h});
}

Result<void> TrialView::begin(const TrialViewParams& p) {
  Impl& s = *impl_;
  const TrialViewParams key = sceneKey(p);
  Prepared* found = nullptr;
  for (auto& q : s.prepared)
    if (q->key == key) found = q.get();
  if (found) {
    if (auto ok = s.activate(*found); !ok) return ok;
  } else if (auto ok = s.buildScene(p); !ok) {  // not prepared ahead: made now
    return ok;
  }
  s.currentTrial = p;
  s.started = false;
  s.frame = 0;
  s.input = {};
  ++s.trialsBegun;
  s.ctx->setTitle(p.title);  // last: what the window shows from here belongs to this trial
  return {};
}

Result<void> TrialView::prepare(const std::vector<TrialViewParams>& trials) {
  Impl& s = *impl_;
  std::vector<TrialViewParams> todo;
  for (const TrialViewParams& t : trials) {
    const TrialViewParams key = sceneKey(t);
    bool known = std::find(todo.begin(), todo.end(), key) != todo.end();
    for (const auto& q : s.prepared) known = known || q->key == key;
    if (!known) todo.push_back(key);
  }
  // Each system and data set with a reference target needs its reference view's image once.
  std::vector<TrialViewParams> refs;
  for (const TrialViewParams& t : trials) {
    if (!t.referenceUnit) continue;
    const TrialViewParams key = ReferenceRenderer::key(t);
    bool known = std::find(refs.begin(), refs.end(), key) != refs.end();
    for (const auto& r : s.references) known = known || r.first == key;
    if (!known) refs.push_back(key);
  }
  const std::size_t total = todo.size() + refs.size();
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < total; ++i) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    std::string eta = "estimating the time left";
    if (i > 0) eta = strf("about %.0f s left", elapsed / i * (total - i));
    const TrialViewParams& item = i < todo.size() ? todo[i] : refs[i - todo.size()];
    const std::string what =
        i < todo.size() ? std::string(toString(item.system)) + " " + std::string(toString(item.cue))
                        : std::string(toString(item.system)) + " reference";
    std::fprintf(stderr, "[study] preparing %zu of %zu (%s): %.0f s so far, %s\n", i + 1, total,
                 what.c_str(), elapsed, eta.c_str());
    if (s.ctx) {
      ScreenText t;
      t.heading = "Preparing the session...";
      t.lines = {strf("Making the pictures %zu of %zu (%s).", i + 1, total, what.c_str()),
                 eta + ". Please wait."};
      t.progress = static_cast<double>(i) / total;
      s.ctx->setTitle("DepthCue study: preparing");
      (void)s.dropPendingInput();
      if (auto ok = s.drawScreen(t); !ok) return ok;
    }
    if (s.stop && s.stop()) return {};
    if (i < todo.size()) {
      if (auto ok = s.buildScene(item); !ok) return ok;
    } else if (auto r = s.reference(item); !r) {
      return std::unexpected(r.error());
    }
  }
  std::size_t bytes = 0;
  // All held as 8-bit until their trial: the first begin() uploads its scene again.
  for (auto& q : s.prepared) {
    q->scene->suspend();
    bytes += q->scene->frameBytes();
  }
  s.current = nullptr;
  std::fprintf(stderr,
               "[study] prepared %zu condition(s) and %zu reference view(s) in %.1f s: frames %.0f "
               "MB held (8-bit when not shown), peak memory %.0f MB\n",
               todo.size(), refs.size(), std::chrono::duration<double>(Clock::now() - t0).count(),
               bytes / 1e6, peakRssMb());
  return {};
}

Result<void> TrialView::Impl::activate(Prepared& prep) {
  if (current == &prep) return {};
  if (current) current->scene->suspend();
  current = &prep;
  scene = prep.scene.get();
  volume = prep.volume;
  const glm::ivec2 eye = scene->eyeSize();
  if (auto ok = openWindow(prep.key.title, composedSize(scene->mode(), eye.x, eye.y)); !ok)
    return ok;
  return scene->upload(*presenter);
}

Result<void> TrialView::Impl::buildScene(const TrialViewParams& p) {
  Impl& s = *this;
  auto volume = s.loadVolume(p);
  if (!volume) return std::unexpected(volume.error());
  Prepared prep;
  prep.key = sceneKey(p);
  prep.volume = *volume;
  VolumeSceneParams params = sceneParams(p, *prep.volume);
  auto second = secondTrialVolume(p, *prep.volume, params);
  if (!second) return std::unexpected(second.error());
  prep.second = std::move(*second);
  switch (p.system) {
    case StudySystem::kXray: {
      auto x = xrayScene(*prep.volume, p, params.mode);
      if (!x) return std::unexpected(x.error());
      prep.scene = makeXrayLoopScene(std::move(*x), nullptr, stderr);
      break;
    }
    case StudySystem::kVolume: {
      auto tf = resolveTransferFunction(p.transferFunction, *prep.volume);
      if (!tf) return std::unexpected(tf.error());
      if (p.highlightUnit) {  // the target bead repainted, which the phantom's colours show red
        const auto& u = *p.highlightUnit;
        auto h = withTargetBead(*prep.volume, {u[0], u[1], u[2]}, p.highlightRadiusUnit);
        if (!h) return std::unexpected(h.error());
        prep.highlighted = std::make_unique<Volume>(std::move(*h));
        *tf = withTargetColour(*tf);
      }
      auto scene =
          VolumeScene::create(prep.highlighted ? *prep.highlighted : *prep.volume, *tf, params);
      if (!scene) return std::unexpected(scene.error());
      if (!(*scene)->techniqueNote().empty())
        std::fprintf(stderr, "[study] %s\n", (*scene)->techniqueNote().c_str());
      // A region or probe follows the participant's cursor live, as in `view`.
      if (follows(p.technique.technique)) (*scene)->followLive(LiveOptions{});
      prep.volumeScene = std::move(*scene);
      prep.tf = *tf;
      prep.scene = makeVolumeLoopScene(*prep.volumeScene, stderr);
      prep.renderer = "raycast";
      break;
    }
  }
  if (s.current) s.current->scene->suspend();
  s.prepared.push_back(std::make_unique<Prepared>(std::move(prep)));
  s.current = s.prepared.back().get();
  s.scene = s.current->scene.get();
  s.volume = s.current->volume;
  const glm::ivec2 eye = s.scene->eyeSize();
  if (auto ok = s.openWindow(p.title, composedSize(s.scene->mode(), eye.x, eye.y)); !ok) return ok;
  if (p.system == StudySystem::kVolume) {
    if (auto ok = s.chooseRenderer(p, *s.current); !ok) return ok;
  }
  return s.scene->prepare(*s.presenter);
}

Result<void> TrialView::Impl::chooseRenderer(const TrialViewParams& p, Prepared& prep) {
  RendererSituation where{std::nullopt, false, p.technique.technique};
  if (p.renderer != VolumeRenderer::kRaycast && ctx) {
    if (auto ok = ctx->makeCurrent(); !ok) return ok;
    where.gl = currentGlRenderer();
  }
  auto choice = viewer::chooseRenderer(p.renderer, where, "renderer");
  if (!choice) return std::unexpected(choice.error());
  std::fprintf(stderr, "[study] renderer %s: %s\n", std::string(toString(choice->renderer)).c_str(),
               choice->why.c_str());
  if (choice->renderer != VolumeRenderer::kStack) return {};
  const Volume& shown = prep.highlighted ? *prep.highlighted : *prep.volume;
  auto live = LiveStackScene::create(*prep.volumeScene, shown, prep.tf);
  if (!live) return std::unexpected(live.error());
  prep.scene = makeStackLoopScene(*prep.volumeScene, std::move(*live), stderr);
  prep.renderer = "stack";
  if (current == &prep) scene = prep.scene.get();
  return {};
}

Result<Clock::time_point> TrialView::present(const std::array<double, 3>& cursorUnit) {
  Impl& s = *impl_;
  if (!s.scene) return makeError(ErrorCode::kInternal, "no trial has begun");
  if (!s.started) {
    // Whatever arrived before the trial's first frame is discarded, not an answer.
    if (!s.dropPendingInput())
      return makeError(ErrorCode::kIo, "the participant closed the window");
  } else if (!s.ctx->pollEvents()) {
    return makeError(ErrorCode::kIo, "the participant closed the window");
  }
  const double t = s.started ? std::chrono::duration<double>(Clock::now() - s.first).count() : 0.0;
  s.cursor.setWorld(s.worldFromUnit(cursorUnit));
  s.frame = s.scene->frameAt(t);
  // The first stimulus frame shows the live region or probe at the cursor (its time starts
  // at this frame's swap); later frames never wait for the worker.
  if (!s.started)
    if (auto ok = s.scene->awaitFocus(s.frame, s.cursor, kFirstFocusWaitS); !ok)
      return std::unexpected(ok.error());
  if (auto ok = drawFrame(*s.scene, *s.presenter, *s.ctx, s.frame, s.cursor, s.scratch); !ok)
    return std::unexpected(ok.error());
  if (auto ok = s.drawLabel(); !ok) return std::unexpected(ok.error());
  if (!s.started && s.trialsBegun <= 2) s.screenshot(strf("trial-%d", s.trialsBegun));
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
  if (!s.scene || !s.started) return out;
  const double t = std::chrono::duration<double>(Clock::now() - s.first).count();
  // The region or probe placed by keys, as in `view`; the wheel sizes a placed probe, else it
  // moves the cursor in depth.
  for (const auto& [key, mods] : s.input.keys) (void)s.scene->focusKey(key, mods, s.cursor);
  for (double dy : s.input.scrolls)
    if (!s.scene->focusScroll(dy)) s.input.depthMm += 2.0 * dy;
  const bool moved = s.input.mouseMoved || s.input.depthMm != 0;
  if (s.input.mouseMoved)
    (void)pointCursorAt(*s.scene, *s.presenter, s.frame, s.input.mouse, s.cursor);
  if (s.input.depthMm != 0) (void)s.scene->moveDepth(s.frame, s.input.depthMm, s.cursor);
  if (moved) out.push_back({false, s.unitFromWorld(s.cursor.world()), t});
  if (s.input.escape) {
    TrialViewAction esc{false, s.unitFromWorld(s.cursor.world()), t};
    esc.escape = true;
    out.push_back(esc);
  } else if (s.input.reference && s.currentTrial && s.currentTrial->referenceUnit) {
    TrialViewAction ref{false, s.unitFromWorld(s.cursor.world()), t};
    ref.reference = true;
    out.push_back(ref);
  } else if (s.input.confirm) {
    out.push_back({true, {}, t});
  }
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
  auto volume = openTrialVolume(p);
  if (!volume) return std::unexpected(volume.error());
  VolumeSceneParams params = sceneParams(p, *volume);
  auto second = secondTrialVolume(p, *volume, params);
  if (!second) return std::unexpected(second.error());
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
  auto tf = resolveTransferFunction(p.transferFunction, *volume);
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

struct ReferenceRenderer::Impl {
  const Volume* volume = nullptr;
  std::unique_ptr<Volume> second;  // the technique's second volume, when it has one
  std::unique_ptr<XrayScene> xray;
  std::unique_ptr<VolumeScene> vscene;
  std::optional<StereoRig> rig;
  Image plain;

  Result<glm::dvec2> project(const glm::dvec3& w) const {
    if (xray) {
      auto pr = xray->project(0, w);
      if (!pr) return std::unexpected(pr.error());
      return pr->views[0].pixel;
    }
    return glm::dvec2(rig->project(Eye::kCentre, w));
  }
};

ReferenceRenderer::ReferenceRenderer() : impl_(std::make_unique<Impl>()) {}
ReferenceRenderer::~ReferenceRenderer() = default;

TrialViewParams ReferenceRenderer::key(const TrialViewParams& trial) {
  TrialViewParams p = sceneKey(trial);
  p.cue = Cue::kMotion;  // one image, no second eye
  p.xray.motionFrames = 1;
  p.highlightUnit.reset();
  p.highlightRadiusUnit = 0;
  return p;
}

Result<std::unique_ptr<ReferenceRenderer>> ReferenceRenderer::create(const Volume& volume,
                                                                     const TrialViewParams& trial) {
  const TrialViewParams p = key(trial);
  VolumeSceneParams params = sceneParams(p, volume);
  std::unique_ptr<ReferenceRenderer> out(new ReferenceRenderer());
  Impl& r = *out->impl_;
  r.volume = &volume;
  auto second = secondTrialVolume(p, volume, params);
  if (!second) return std::unexpected(second.error());
  r.second = std::move(*second);
  if (p.system == StudySystem::kXray) {
    auto scene = xrayScene(volume, p, params.mode);
    if (!scene) return std::unexpected(scene.error());
    r.xray = std::move(*scene);
    r.plain = r.xray->frame(0).left;
  } else {
    auto tf = resolveTransferFunction(p.transferFunction, volume);
    if (!tf) return std::unexpected(tf.error());
    auto scene = VolumeScene::create(volume, *tf, params);
    if (!scene) return std::unexpected(scene.error());
    r.vscene = std::move(*scene);
    auto f = r.vscene->renderFrame(0.0);
    if (!f) return std::unexpected(f.error());
    r.plain = std::move(f->left);
    auto rig = r.vscene->rigAt(0.0);
    if (!rig) return std::unexpected(rig.error());
    r.rig = *rig;
  }
  return out;
}

const Image& ReferenceRenderer::plain() const {
  return impl_->plain;
}

Result<ReferenceView> ReferenceRenderer::view(const std::array<double, 3>& targetUnit,
                                              double targetRadiusUnit) const {
  const Impl& r = *impl_;
  const Volume& volume = *r.volume;
  const glm::dvec3 voxel = volume.voxelFromUnit({targetUnit[0], targetUnit[1], targetUnit[2]});
  const glm::dvec3 centre(volume.worldFromVoxel() * glm::dvec4(voxel, 1.0));
  const auto box = volume.worldBounds();
  const glm::dvec3 side = box[1] - box[0];
  const double radiusWorld = targetRadiusUnit * std::max({side.x, side.y, side.z});
  ReferenceView out;
  out.plain = r.plain;
  auto c = r.project(centre);
  if (!c) return std::unexpected(c.error());
  out.targetPx = *c;
  // The ring clears the target's outline (its six axis points' projections) by half again.
  double extentPx = 0;
  for (int a = 0; a < 3; ++a) {
    glm::dvec3 q = centre;
    q[a] += radiusWorld;
    auto e = r.project(q);
    if (!e) return std::unexpected(e.error());
    extentPx = std::max(extentPx, glm::length(*e - *c));
  }
  out.ringRadiusPx = std::max(6.0, 1.5 * extentPx + 3.0);
  out.image = out.plain;
  drawRing(out.image, out.targetPx, out.ringRadiusPx, {0.1f, 1.0f, 0.2f});
  return out;
}

Result<ReferenceView> renderReferenceView(const TrialViewParams& trial,
                                          const std::array<double, 3>& targetUnit,
                                          double targetRadiusUnit) {
  auto volume = openTrialVolume(trial);
  if (!volume) return std::unexpected(volume.error());
  auto renderer = ReferenceRenderer::create(*volume, trial);
  if (!renderer) return std::unexpected(renderer.error());
  return (*renderer)->view(targetUnit, targetRadiusUnit);
}

Result<const Volume*> TrialView::Impl::loadVolume(const TrialViewParams& p) {
  // One volume per source and spacing: two data sets may read one file at two voxel sizes.
  std::string key = p.source;
  if (p.spacingMm)
    key += strf("|%.17g,%.17g,%.17g", (*p.spacingMm)[0], (*p.spacingMm)[1], (*p.spacingMm)[2]);
  key += "|" + p.orientation;
  auto it = volumes.find(key);
  if (it == volumes.end()) {
    auto v = openTrialVolume(p);
    if (!v) return std::unexpected(v.error());
    it = volumes.emplace(key, std::make_unique<Volume>(std::move(*v))).first;
  }
  return it->second.get();
}

Result<const ReferenceRenderer*> TrialView::Impl::reference(const TrialViewParams& p) {
  const TrialViewParams key = ReferenceRenderer::key(p);
  for (const auto& [k, r] : references)
    if (k == key) return r.get();
  auto v = loadVolume(p);
  if (!v) return std::unexpected(v.error());
  auto r = ReferenceRenderer::create(**v, key);
  if (!r) return std::unexpected(r.error());
  references.emplace_back(key, std::move(*r));
  return references.back().second.get();
}

std::optional<double> TrialView::eyeSeparationMm() const {
  return impl_->scene ? impl_->scene->eyeSeparationMm() : std::nullopt;
}

bool TrialView::hasReference() const {
  return impl_->currentTrial && impl_->currentTrial->referenceUnit;
}

std::string TrialView::renderer() const {
  return impl_->current ? impl_->current->renderer : std::string();
}

Result<ScreenKey> TrialView::showReference(const ScreenText& text) {
  Impl& s = *impl_;
  if (!hasReference()) return ScreenKey::kEnter;
  const TrialViewParams& p = *s.currentTrial;
  auto r = s.reference(p);
  if (!r) return std::unexpected(r.error());
  auto view = (*r)->view(*p.referenceUnit, p.referenceRadiusUnit);
  if (!view) return std::unexpected(view.error());
  ScreenText t = text;
  t.picture = &view->image;
  if (t.shotName.empty()) t.shotName = "reference";
  return showScreen(t, true);
}

Result<ScreenKey> TrialView::showScreen(const ScreenText& text, bool wait, std::string* typed) {
  Impl& s = *impl_;
  if (!s.ctx) {
    if (auto ok = s.openWindow("DepthCue study", {1024, 640}); !ok)
      return std::unexpected(ok.error());
  }
  if (!s.dropPendingInput()) return makeError(ErrorCode::kIo, "the participant closed the window");
  ScreenText t = text;
  if (typed) t.entry = printable(*typed);
  if (auto ok = s.drawScreen(t); !ok) return std::unexpected(ok.error());
  if (!wait) return ScreenKey::kOther;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
    if (s.stop && s.stop()) return ScreenKey::kStopped;
    if (!s.ctx->pollEvents()) return makeError(ErrorCode::kIo, "the participant closed the window");
    Input in = s.takeInput();
    if (typed) {
      if (in.escape) return ScreenKey::kEscape;
      const bool changed = !in.typed.empty() || in.backspaces > 0;
      for (int i = 0; i < in.backspaces; ++i) popUtf8(*typed);
      *typed += in.typed;
      // Space confirms elsewhere; in a text box it is a character, and only Enter ends it.
      if (in.enter) return ScreenKey::kEnter;
      if (changed) {
        t.entry = printable(*typed);
        if (auto ok = s.drawScreen(t); !ok) return std::unexpected(ok.error());
      }
      continue;
    }
    if (in.escape) return ScreenKey::kEscape;
    if (in.confirm) return ScreenKey::kEnter;
    if (in.otherKeys > 0) return ScreenKey::kOther;
  }
}

Result<ScreenKey> TrialView::showTarget(const std::array<double, 3>& targetUnit,
                                        const std::array<double, 3>& placedUnit,
                                        const std::string& text) {
  Impl& s = *impl_;
  if (!s.scene) return makeError(ErrorCode::kInternal, "no trial has begun");
  const std::string kept = std::exchange(s.label, text);
  Cursor3D shown;
  shown.setWorld(s.worldFromUnit(placedUnit));
  (void)shown.confirm();
  shown.setWorld(s.worldFromUnit(targetUnit));
  (void)s.dropPendingInput();
  const auto t0 = Clock::now();
  Result<ScreenKey> result = ScreenKey::kOther;
  for (;;) {
    if (s.stop && s.stop()) {
      result = ScreenKey::kStopped;
      break;
    }
    if (!s.ctx->pollEvents()) {
      result = makeError(ErrorCode::kIo, "the participant closed the window");
      break;
    }
    const Input in = s.takeInput();
    if (in.confirm || in.escape) {
      result = in.escape ? ScreenKey::kEscape : ScreenKey::kEnter;
      break;
    }
    const int frame = s.scene->frameAt(std::chrono::duration<double>(Clock::now() - t0).count());
    auto ok = drawFrame(*s.scene, *s.presenter, *s.ctx, frame, shown, s.scratch);
    if (ok) ok = s.drawLabel();
    if (ok) s.screenshot("practice-target");
    if (ok) ok = s.ctx->present();
    if (!ok) {
      result = std::unexpected(ok.error());
      break;
    }
  }
  s.label = kept;
  return result;
}

}  // namespace dc::viewer
