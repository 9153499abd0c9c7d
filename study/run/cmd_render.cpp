// depthcue render SOURCE --out FILE: one mono view of a volume through the CPU ray caster;
// depthcue bench raycast: its error against run time (bench_raycast.cpp).
#include <cstdio>
#include <memory>

#include "study/run/bench_raycast.h"
#include "study/run/commands.h"
#include "study/run/render_view.h"
#include "volume/image.h"
#include "volume/raycaster.h"
#include "volume/volume_io.h"

namespace dc::cli {
namespace {

void addViewOptions(CLI::App* sub, RenderOptions& o) {
  sub->add_option("--azimuth", o.azimuth, "degrees about +y from +z")->capture_default_str();
  sub->add_option("--elevation", o.elevation, "degrees towards +y")->capture_default_str();
  sub->add_option("--distance", o.distance, "eye to volume centre (world units; 0: fit)")
      ->capture_default_str();
  sub->add_option("--fov", o.fov, "vertical field of view, degrees")->capture_default_str();
  sub->add_option("--width", o.width, "image width, pixels")->capture_default_str();
  sub->add_option("--height", o.height, "image height, pixels")->capture_default_str();
  sub->add_option("--mode", o.mode, "dvr|mip|minip|additive")->capture_default_str();
  sub->add_option("--tf", o.tf, "transfer function preset or JSON file (auto: from the data)")
      ->capture_default_str();
  sub->add_flag("--shading", o.shading, "Phong shading from the gradient");
  sub->add_option("--classification", o.classification, "pre|post")->capture_default_str();
  sub->add_option("--step", o.step, "sample step in voxels")->capture_default_str();
  sub->add_option("--depth-cue", o.depthCue, "none|chromo|atmos")->capture_default_str();
  sub->add_option("--cue-strength", o.cueStrength, "depth cue strength in [0, 1]");
  sub->add_option("--threads", o.threads, "worker threads (0: all)")->capture_default_str();
}

int runRender(const RenderOptions& o) {
  auto vol = openVolume(o.source);
  if (!vol) return report(vol.error());
  auto view = buildRenderView(o, *vol);
  if (!view) return report(view.error());
  RenderStats stats;
  const RayCaster caster(*vol, view->tf, o.threads);
  auto image = caster.render(view->camera, view->settings, {}, &stats);
  if (!image) return report(image.error());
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
  sub->add_option("source", o->source, "volume file, folder or phantom:head[:N]")->required();
  sub->add_option("--out", o->out, "output image (.png, .tif, .exr)")->required();
  addViewOptions(sub, *o);
  sub->callback([o, &sel = r.selected] { sel = [o] { return runRender(*o); }; });
  registerBenchRaycast(r);
}

}  // namespace dc::cli
