// depthcue render SOURCE --out FILE: one mono view of a volume through the CPU ray caster (its
// error against run time: depthcue bench raycast, bench/raycast.cpp).
#include <cstdio>
#include <memory>

#include "study/run/commands.h"
#include "study/run/option_checks.h"
#include "study/run/render_view.h"
#include "study/run/technique_options.h"
#include "study/run/volume_source.h"
#include "viewer/stereo_options.h"
#include "volume/data_units.h"
#include "volume/image.h"
#include "volume/raycaster.h"
#include "volume/tf_fit.h"
#include "volume/volume_io.h"

namespace dc::study::cli {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

void addViewOptions(CLI::App* sub, RenderOptions& o) {
  addGeometryOptions(sub, o.sourceGeometry);
  addViewOption(sub, o.view);
  sub->add_option("--azimuth", o.azimuth,
                  "degrees about the view's up axis (default 0 from an anatomical view; 30 "
                  "about +y from +z with --view volume)")
      ->check(realIn(-360, 360))
      ->capture_default_str();
  sub->add_option("--elevation", o.elevation,
                  "degrees towards the view's up axis (default 0 from an anatomical view; 15 "
                  "with --view volume)")
      ->check(realIn(-90, 90))
      ->capture_default_str();
  sub->add_option("--distance", o.distance, "eye to volume centre (world units; 0: fit)")
      ->check(realIn(0, 1e6))
      ->capture_default_str();
  sub->add_option("--fov", o.fov, "vertical field of view, degrees")
      ->check(realIn(0, 180, Ends::kOpen))
      ->capture_default_str();
  sub->add_option("--width", o.width, "image width, pixels")
      ->check(integerIn(1, 16384))
      ->capture_default_str();
  sub->add_option("--height", o.height, "image height, pixels")
      ->check(integerIn(1, 16384))
      ->capture_default_str();
  sub->add_option("--mode", o.mode, nameList(kCompositeModeNames, "|"))->capture_default_str();
  sub->add_option("--tf", o.tf,
                  "transfer function: a preset, a JSON file or \"list\" (print the presets); "
                  "presets:\n" +
                      TransferFunction::presetList())
      ->capture_default_str();
  sub->add_flag("--shading", o.shading, "Phong shading from the gradient");
  sub->add_option("--classification", o.classification, nameList(kClassificationNames, "|"))
      ->capture_default_str();
  sub->add_option("--step", o.step, "sample step in voxels")
      ->check(realIn(0.001, 16))
      ->capture_default_str();
  sub->add_option("--depth-cue", o.depthCue, nameList(kDepthCueNames, "|"))->capture_default_str();
  sub->add_option("--cue-strength", o.cueStrength, "depth cue strength (default: 1, atmos 0.7)")
      ->check(realIn(0, 1));
  sub->add_option("--threads", o.threads, "worker threads (0: all)")
      ->check(integerIn(0, 1024))
      ->capture_default_str();
}

// A bad-input error about the volume that names no file names the source it came from.
Error namingSource(Error e, const std::string& source) {
  if (e.code == ErrorCode::kBadInput && e.file.empty()) e.file = source;
  return e;
}

// --stereo: the composed stereo pair for a display profile (viewer/stereo_options.h).
struct StereoRenderOptions {
  std::string mode, display = "desktop", camera = "off-axis";
  double eyeSeparation = -1, budget = kDefaultParallaxBudgetDeg;
};

int runStereoRender(const RenderOptions& o, const StereoRenderOptions& st, const Volume& vol,
                    const RenderView& view, const TechniqueParams& technique) {
  StereoOptions so;
  so.mode = st.mode;
  so.display = st.display;
  so.camera = st.camera;
  so.eyeSeparationMm = st.eyeSeparation;
  so.budgetDeg = st.budget;
  auto anatomical = resolveView(o.view, o.source);
  if (!anatomical) return report(anatomical.error());
  const glm::dvec2 angles = viewAngles(o, anatomical->has_value());
  so.azimuthDeg = angles.x;
  so.elevationDeg = angles.y;
  so.technique = technique;
  auto params = sceneParamsFromOptions(so);
  if (!params) return report(params.error());
  params->viewFromWorld = viewRotation(vol, *anatomical);
  params->eyeWidthPx = o.width;
  params->eyeHeightPx = o.height;
  params->render = view.settings;
  auto stereo = renderStereoImage(vol, view.tf, *params);
  if (!stereo) return report(namingSource(stereo.error(), o.source));
  if (auto w = writeImage(o.out, stereo->image); !w) return report(w.error());
  std::fprintf(stderr, "[render] %s: %dx%d stereo %s\n", o.out.c_str(), stereo->image.width,
               stereo->image.height, stereo->summary.c_str());
  return 0;
}

int runRender(const RenderOptions& o, const StereoRenderOptions& st, const TechniqueOptions& to) {
  auto technique = techniqueParams(to);
  if (!technique) return report(technique.error());
  std::optional<TechniqueParams> sceneTechniqueParams;
  if (!st.mode.empty()) {
    auto t = sceneTechnique(to);
    if (!t) return report(t.error());
    sceneTechniqueParams = *t;
  }
  auto vol = openSource(o.source, o.sourceGeometry);
  if (!vol) return report(vol.error());
  auto view = buildRenderView(o, *vol);
  if (!view) return report(view.error());
  const DataUnits units = detectDataUnits(*vol);
  noteOnSuccess("[units] " + o.source + ": " + describe(units));
  if (view->settings.mode == CompositeMode::kMinip) {
    // MinIP of the body, not of the air around it (the air is on every ray).
    auto body = bodyOnly(*vol, units);
    if (!body) return report(body.error());
    *vol = std::move(*body);
  }
  if (sceneTechniqueParams) return runStereoRender(o, st, *vol, *view, *sceneTechniqueParams);
  if (technique->technique != Technique::kPlain) {
    auto im = renderTechnique(to, *technique, *vol, o.source, *view, o.threads);
    if (!im) return report(namingSource(im.error(), o.source));
    if (auto w = writeImage(o.out, im->image); !w) return report(w.error());
    std::fprintf(stderr, "[render] %s: %dx%d %s\n", o.out.c_str(), o.width, o.height,
                 im->summary.c_str());
    return 0;
  }
  RenderStats stats;
  const RayCaster caster(*vol, view->tf, o.threads);
  auto image = caster.render(view->camera, view->settings, {}, &stats);
  if (!image) return report(namingSource(image.error(), o.source));
  if (view->settings.mode == CompositeMode::kAdditive) autoExposure(*image);
  if (auto w = writeImage(o.out, *image); !w) return report(w.error());
  std::fprintf(stderr, "[render] %s: %dx%d %s in %.1f ms (%.1f ms CPU, %lld samples)\n",
               o.out.c_str(), o.width, o.height, std::string(toString(view->settings.mode)).c_str(),
               stats.milliseconds, stats.cpuMilliseconds, static_cast<long long>(stats.samples));
  return 0;
}

}  // namespace

void registerRender(Registry& r) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* sub = r.app.add_subcommand("render", "render a mono view of a volume to PNG/TIFF/EXR");
  // Both required, except with --tf list (checked when the command runs).
  sub->add_option("source", o->source, "volume file, folder or phantom:head[:N] (required)");
  sub->add_option("--out", o->out, "output image (.png, .tif, .exr) (required)");
  addViewOptions(sub, *o);
  auto st = std::make_shared<StereoRenderOptions>();
  sub->add_option("--stereo", st->mode,
                  "write the composed stereo pair in this output mode (" + outputModeList(false) +
                      "); --width/--height are per eye, the display sets the frustum");
  sub->add_option("--display", st->display,
                  "stereo: display profile (desktop, 3dtv, "
                  "stereoscope or a JSON file)")
      ->capture_default_str();
  sub->add_option("--camera", st->camera, "stereo: off-axis, on-axis or toe-in")
      ->capture_default_str();
  sub->add_option("--eye-separation", st->eyeSeparation,
                  "stereo: camera separation in mm (default: from the parallax budget)")
      ->check(realIn(0, 1000));
  sub->add_option("--budget", st->budget, "stereo: parallax budget in degrees")
      ->check(realIn(0, 10))
      ->capture_default_str();
  auto to = std::make_shared<TechniqueOptions>();
  addTechniqueOptions(sub, *to);
  addVisibilityOptions(sub, to->visibility);  // render only: view's --window is the X-ray's
  sub->callback([o, st, to, sub, &sel = r.selected] {
    o->azimuthGiven = sub->count("--azimuth") > 0;
    o->elevationGiven = sub->count("--elevation") > 0;
    sel = [o, st, to] {
      if (o->tf == "list") {
        std::printf("%s", TransferFunction::presetList().c_str());
        return 0;
      }
      if (o->source.empty() || o->out.empty())
        return report(badUsage("render: SOURCE and --out are required").error());
      return runRender(*o, *st, *to);
    };
  });
}

}  // namespace dc::study::cli
