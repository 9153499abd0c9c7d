// depthcue view SOURCE: the stereo viewer in a GLFW window (or headless with --headless); its
// cost is measured by depthcue bench stereo and xray-view (bench/stereo.cpp, bench/xray_view.cpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "study/run/commands.h"
#include "study/run/option_checks.h"
#include "study/run/technique_options.h"
#include "study/run/view_xray.h"
#include "study/run/volume_scene_loader.h"
#include "study/run/volume_source.h"
#include "viewer/gl/glfw_window_context.h"
#include "viewer/renderer_choice.h"
#include "viewer/stack_loop_scene.h"
#include "viewer/stereo_compose.h"
#include "viewer/stereo_options.h"
#include "viewer/view_loop.h"

namespace dc::study::cli {
using namespace dc::volume;
using namespace dc::xray;
using namespace dc::viewer;
namespace {

struct ViewOpts {
  std::string source;
  std::string tf;  // empty: "phantom-beads" for phantoms, else "ct-bone"
  StereoOptions stereo;
  SourceGeometry sourceGeometry;  // --spacing, --orientation
  std::string view = "auto";      // --view (the volume system)
  bool headless = false;
  int quitAfter = 0;
  std::string screenshot;
  std::string input;  // scripted input events (headless tests, demos)
  bool noVsync = false;
  // X-ray
  std::string system = "volume";
  std::string geometry;
  int widthPx = 512;
  double thetaDeg = 0;
  std::string stereoAngle = "4";  // degrees, or "auto": planned for the parallax budget
  int framesApart = 1;
  std::vector<double> window;  // X-ray display window LO,HI
  bool framesGiven = false, amplitudeGiven = false;
  TechniqueOptions technique;       // seed 000's region enhancement (volume system)
  std::string renderer = "auto";    // --renderer (viewer/renderer_choice.h)
  std::string compositing = "dvr";  // --compositing (volume system)
};

void addStereoOptions(CLI::App* sub, StereoOptions& s) {
  sub->add_option("--mode", s.mode,
                  "output mode: " + outputModeList() + " (default: the display's)");
  sub->add_option("--cue", s.cue, "depth cue: " + nameList(kCueNames))->capture_default_str();
  sub->add_option("--display", s.display,
                  "display profile: desktop, 3dtv, stereoscope or a JSON file")
      ->capture_default_str();
  sub->add_option("--camera", s.camera, "stereo camera: " + cameraModelList())
      ->capture_default_str();
  sub->add_option("--eye-separation", s.eyeSeparationMm,
                  "camera separation in mm (default: from the parallax budget)")
      ->check(realIn(0, 1000));
  sub->add_option("--budget", s.budgetDeg, "parallax budget in degrees")
      ->check(realIn(0, 10))
      ->capture_default_str();
  sub->add_option("--size", s.size, "pixels per eye side (0: from the display)")
      ->check(integerIn(0, 16384))
      ->capture_default_str();
  sub->add_option("--azimuth", s.azimuthDeg, "view azimuth, degrees (from --view)")
      ->check(realIn(-360, 360))
      ->capture_default_str();
  sub->add_option("--elevation", s.elevationDeg, "view elevation, degrees (from --view)")
      ->check(realIn(-90, 90))
      ->capture_default_str();
  sub->add_option("--motion", s.motion, nameList(kMotionKindNames))->capture_default_str();
  sub->add_option("--amplitude", s.amplitudeDeg, "rocking amplitude, degrees")
      ->check(realIn(0, 180))
      ->capture_default_str();
  sub->add_option("--period", s.periodS, "rocking period (or one turn), seconds")
      ->check(realIn(0, 3600))
      ->capture_default_str();
  sub->add_option("--frames", s.frames, "frames per period precomputed")
      ->check(integerIn(1, 10000))
      ->capture_default_str();
  sub->add_option("--strategy", s.strategy, "stereo pair: exact (two renders) or shared (warp)")
      ->capture_default_str();
}

Result<std::unique_ptr<RenderContext>> openContext(const ViewOpts& o, int w, int h, bool quad) {
  if (o.headless) return makeOffscreenContext(w, h);
  return makeWindowContext(
      {w, h, "DepthCue: " + o.source, quad, !o.noVsync, true, outputModeList(false)});
}

// The input script, and a display when a window will be needed: both checked before any work.
Result<ViewLoopOptions> loopOptions(const ViewOpts& o) {
  if (!o.headless)
    if (auto ok = checkWindowSystem(); !ok) return std::unexpected(ok.error());
  ViewLoopOptions lo;
  lo.quitAfterFrames = o.headless && o.quitAfter == 0 ? 1 : o.quitAfter;
  lo.screenshotPath = o.screenshot;
  if (!o.input.empty()) {
    auto script = loadScriptedInput(o.input);
    if (!script) return std::unexpected(script.error());
    lo.script = std::move(*script);
  }
  return lo;
}

// The X-ray scene: a pair at --theta and --theta + --stereo-angle, or the rocking sequence.
int runXrayView(const ViewOpts& o) {
  auto params = sceneParamsFromOptions(o.stereo);
  if (!params) return report(params.error());
  if (o.headless && params->mode == OutputMode::kQuadBuffer) {
    return report(badUsage("quad-buffer output needs a stereo window; headless, choose one of " +
                           outputModeList(false))
                      .error());
  }
  auto lo = loopOptions(o);  // a bad input script is refused before any work
  if (!lo) return report(lo.error());
  XrayViewRequest req;
  req.source = o.source;
  req.sourceGeometry = o.sourceGeometry;
  req.geometry = o.geometry;
  req.widthPx = o.widthPx;
  req.framesApart = o.framesApart;
  req.scene.mode = params->mode;
  req.scene.cue = params->cue;
  req.scene.thetaLeftDeg = o.thetaDeg;
  if (o.stereoAngle == "auto") {
    req.planBudget = ParallaxBudget::onScreen(o.stereo.budgetDeg, params->display.viewingDistanceMm,
                                              params->display.mmPerPixelX());
  } else {
    char* end = nullptr;
    const double angle = std::strtod(o.stereoAngle.c_str(), &end);
    if (end == o.stereoAngle.c_str() || *end != '\0' || !std::isfinite(angle))
      return report(
          badUsage("--stereo-angle must be degrees or auto, not \"" + o.stereoAngle + "\"")
              .error());
    req.scene.thetaRightDeg = o.thetaDeg + angle;
  }
  // The gantry sweeps less than a volume rocks: 24 frames over ±10° unless asked otherwise.
  req.scene.rockFrames = o.framesGiven ? o.stereo.frames : 24;
  req.scene.rockAmplitudeDeg = o.amplitudeGiven ? o.stereo.amplitudeDeg : 10.0;
  req.scene.rockPeriodS = o.stereo.periodS;
  if (o.window.size() == 3)
    return report(badUsage("--window: the X-ray display window is two numbers LO,HI").error());
  if (o.window.size() == 2) req.scene.displayWindow = glm::dvec2(o.window[0], o.window[1]);
  XraySourceCache cache;
  auto view = makeXrayView(req, cache);
  if (!view) return report(view.error());
  for (const std::string& line : view->log) std::fprintf(stderr, "[view] %s\n", line.c_str());
  XrayScene& scene = *view->scene;
  const OutputMode mode = scene.effectiveMode();
  const glm::ivec2 size = composedSize(mode, scene.eyeWidth(), scene.eyeHeight());
  auto ctx = openContext(o, size.x, size.y, scene.params().mode == OutputMode::kQuadBuffer);
  if (!ctx) return report(ctx.error());
  std::fprintf(stderr, "[view] X-ray %d × %d px per image; %s\n", scene.eyeWidth(),
               scene.eyeHeight(), (*ctx)->description().c_str());
  lo->markers = view->markers;
  XraySceneMaker remake = [req, &cache](Cue cue) -> Result<std::unique_ptr<XrayScene>> {
    XrayViewRequest r = req;
    r.scene.cue = cue;
    auto v = makeXrayView(r, cache);
    if (!v) return std::unexpected(v.error());
    return std::move(v->scene);
  };
  if (auto ok = runViewLoop(**ctx, std::move(view->scene), view->cursorStart, remake, *lo); !ok)
    return report(ok.error());
  return 0;
}

int runView(const ViewOpts& o) {
  if (o.system == "xray" && o.view != "auto")
    return report(badUsage("--view is for --system volume (the X-ray system's --theta 0 is "
                           "antero-posterior)")
                      .error());
  if (o.system == "xray" && (o.renderer != "auto" || o.compositing != "dvr"))
    return report(
        badUsage("--renderer and --compositing are for --system volume (the X-ray system shows "
                 "radiographs)")
            .error());
  if (o.system == "xray") return runXrayView(o);
  if (!o.geometry.empty()) return report(badUsage("--geometry is for --system xray").error());
  auto lo = loopOptions(o);
  if (!lo) return report(lo.error());
  TechniqueOptions to = o.technique;
  if (to.technique == "visibility") to.visibility.window = o.window;  // the functional window
  auto technique = sceneTechnique(to, true, true);
  if (!technique) return report(technique.error());
  StereoOptions stereo = o.stereo;
  stereo.technique = *technique;
  stereo.regionFollowsCursor = true;
  stereo.regionPartialStorage = o.technique.partialStorage;
  const VolumeRenderer asked = parseVolumeRenderer(o.renderer).value_or(VolumeRenderer::kAuto);
  if (asked == VolumeRenderer::kStack && o.technique.technique != "plain") {
    // Refused before any work: the stack draws no focus+context technique.
    const RendererSituation where{std::nullopt, o.headless,
                                  parseTechnique(o.technique.technique).value_or(Technique::kDual)};
    if (auto c = chooseRenderer(asked, where); !c) return report(c.error());
  }
  const CompositeMode compositing = parseCompositeMode(o.compositing).value_or(CompositeMode::kDvr);
  auto loaded = loadVolumeScene(o.source, o.tf, stereo, o.sourceGeometry, o.view, compositing,
                                to.second, to.secondTf);
  if (!loaded) return report(loaded.error());
  VolumeScene& scene = *loaded->scene;
  scene.followLive(LiveOptions{});  // the region or probe follows the cursor, updated live
  if (!scene.techniqueNote().empty())
    std::fprintf(stderr, "[view] %s\n", scene.techniqueNote().c_str());
  auto rig = scene.rigAt(0);
  if (!rig) return report(rig.error());
  std::fprintf(stderr, "[view] eye separation %.2f mm%s; %s\n", rig->eyeSeparationMm(),
               rig->usedFallbackSeparation() ? " (0.028 d fallback)" : "",
               rig->parallaxReport().summary().c_str());
  // The budget's rule (eq. 21) widens the eyes as the scene's depth on the display shrinks:
  // say so where that is far beyond a person's eyes, and what narrows it.
  constexpr double kInterocularMm = 65.0;
  if (needsSecondEye(scene.params().cue) && o.stereo.eyeSeparationMm < 0 &&
      rig->eyeSeparationMm() > 2.0 * kInterocularMm)
    std::fprintf(
        stderr,
        "[view] note: the parallax budget's eye separation is %.1fx a %.0f mm "
        "interocular distance (hyperstereo: the two views differ more than in natural "
        "viewing); --eye-separation MM, a smaller --budget or a larger --size narrows it\n",
        rig->eyeSeparationMm() / kInterocularMm, kInterocularMm);
  const EyeViewport& v = scene.viewport();
  const OutputMode mode = scene.params().mode;
  const glm::ivec2 size = mode == OutputMode::kQuadBuffer
                              ? glm::ivec2(v.widthPx, v.heightPx)
                              : composedSize(mode, v.widthPx, v.heightPx);
  if (o.headless && mode == OutputMode::kQuadBuffer) {
    return report(badUsage("quad-buffer output needs a stereo window; headless, choose one of " +
                           outputModeList(false))
                      .error());
  }
  auto ctx = openContext(o, size.x, size.y, mode == OutputMode::kQuadBuffer);
  if (!ctx) return report(ctx.error());
  std::fprintf(stderr, "[view] %s\n", (*ctx)->description().c_str());
  RendererSituation where{std::nullopt, o.headless, technique->technique};
  if (asked != VolumeRenderer::kRaycast) {
    if (auto ok = (*ctx)->makeCurrent(); !ok) return report(ok.error());
    where.gl = currentGlRenderer();
  }
  auto choice = chooseRenderer(asked, where);
  if (!choice) return report(choice.error());
  std::fprintf(stderr, "[view] renderer %s: %s\n", std::string(toString(choice->renderer)).c_str(),
               choice->why.c_str());
  if (choice->renderer == VolumeRenderer::kStack) {
    auto live = LiveStackScene::create(scene, *loaded->volume, loaded->tf);
    if (!live) return report(live.error());
    auto loopScene = makeStackLoopScene(scene, std::move(*live), stderr);
    const auto b = scene.boundsWorld();
    if (auto ok = runViewLoop(**ctx, *loopScene, (b[0] + b[1]) * 0.5, *lo); !ok)
      return report(ok.error());
    return 0;
  }
  if (auto ok = runViewLoop(**ctx, scene, *lo); !ok) return report(ok.error());
  return 0;
}

}  // namespace

void registerView(Registry& r) {
  auto o = std::make_shared<ViewOpts>();
  CLI::App* sub = r.app.add_subcommand(
      "view",
      "open the stereo viewer on a volume or phantom (keys: M/N output mode, C cue, "
      "mouse/wheel/Up/Down cursor, Enter marker, Backspace clear, R pause, Left/Right turn "
      "the volume 5 degrees about the vertical axis (Shift: horizontal), Esc quit; with "
      "--technique region or probe the region or probe follows the cursor, F places it by "
      "keys instead: J/L, K/I, U/O move it along x, y, z, and the probe's X/Y/Z turn it "
      "(Shift: back), -/= or the wheel size it)");
  sub->add_option("source", o->source,
                  "volume file, folder or phantom:head[:N]; with --system xray also a "
                  "sequence.json of `xray prepare`")
      ->required();
  sub->add_option("--tf", o->tf, "transfer function preset or JSON file");
  addGeometryOptions(sub, o->sourceGeometry);
  addViewOption(sub, o->view);
  addStereoOptions(sub, o->stereo);
  sub->add_option("--system", o->system,
                  "volume (rendered) or xray (LODOX radiographs of the volume, or a sequence)")
      ->check(CLI::IsMember({"volume", "xray"}))
      ->capture_default_str();
  sub->add_option("--geometry", o->geometry,
                  "X-ray scanner JSON (default: fitted to the volume, or a sequence index's own)");
  sub->add_option("--width-px", o->widthPx, "X-ray: detector columns of the fitted geometry")
      ->check(CLI::Range(8, 4096))
      ->capture_default_str();
  sub->add_option("--theta", o->thetaDeg, "X-ray: gantry angle of the left image, degrees")
      ->check(realIn(-180, 180))
      ->capture_default_str();
  sub->add_option("--stereo-angle", o->stereoAngle,
                  "X-ray: gantry angle of the right image minus the left, degrees, or auto "
                  "(planned for the display's parallax budget)")
      ->capture_default_str();
  sub->add_option("--window", o->window,
                  "X-ray: line integrals LO,HI shown black to white (default: percentiles 30 "
                  "and 99.8 of the body's pixels); --technique visibility: the ROI's functional "
                  "values LO,HI[,RAMP]")
      ->check(realIn(-1e30, 1e30))
      ->delimiter(',')
      ->expected(2, 3);
  sub->add_option("--frames-apart", o->framesApart,
                  "X-ray sequence: stereo pairs of frames i and i + N")
      ->check(integerIn(1, 100000))
      ->capture_default_str();
  sub->add_option("--input", o->input,
                  "scripted input events: FRAME key NAME | move X Y | click | scroll DY");
  sub->add_flag("--headless", o->headless, "draw offscreen (OSMesa) instead of a window");
  sub->add_option("--quit-after", o->quitAfter, "close after this many presented frames")
      ->check(integerIn(0, 100000000));
  sub->add_option("--screenshot", o->screenshot, "write the last presented frame to this image");
  sub->add_flag("--no-vsync", o->noVsync, "present as fast as possible");
  addTechniqueOptions(sub, o->technique);
  addVisibilityOptions(sub, o->technique.visibility, false);
  sub->add_option("--renderer", o->renderer,
                  "volume renderer: auto (the texture stack live on hardware GL, else the CPU "
                  "ray caster with precomputed frames), raycast or stack")
      ->check(CLI::IsMember({"auto", "raycast", "stack"}))
      ->capture_default_str();
  sub->add_option("--compositing", o->compositing,
                  "volume compositing: " + nameList(kCompositeModeNames))
      ->check(CLI::IsMember({"dvr", "mip", "minip", "additive"}))
      ->capture_default_str();
  sub->callback([o, sub, &sel = r.selected] {
    o->framesGiven = sub->count("--frames") > 0;
    o->amplitudeGiven = sub->count("--amplitude") > 0;
    sel = [o] { return runView(*o); };
  });
}

}  // namespace dc::study::cli
