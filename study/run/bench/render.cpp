// depthcue bench render: the texture stack (GL, headless) and the CPU ray caster against the
// ray caster at 1/8-voxel steps — RMSE and max error on [0, 1] beside the median time per frame
// and memory — for each compositing mode, classification, shading and sampling setting, on the
// head phantom and on a real CT (seed 004 §5.2; issue 3 item 6).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/run/bench/bench.h"
#include "study/run/option_checks.h"
#include "volume/base/format.h"
#include "volume/gl/offscreen_context.h"
#include "volume/gl/texture_stack_renderer.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"
#include "volume/volume_io.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
namespace {

struct RenderOpts {
  int size = 512;
  int phantomSize = 256;
  std::string ct = "auto";  // auto: volumes/CThead of the shared data folder
  std::string data;         // --data (empty: sharedDataDir's search)
  std::vector<double> ctSpacing{1.0, 1.0, 2.0};
  std::string ctTf = "ct-cthead";
  bool ctGiven = false;  // an explicit --ct that cannot be read is an error, the default skipped
  int frames = 3;
  int brickLimit = -1;  // the bricked row's brick side; -1: half the largest dimension, 0: none
  bool quick = false;
  bool json = false;
};

struct Setting {
  CompositeMode mode;
  Classification cls;
  bool shading;
  double step;  // RenderSettings::sampleStep
};

struct RenderRow {
  std::string dataset, method;
  Setting setting;
  int slices = 0;  // texture stack: slices drawn; 0 for the ray caster
  double rmse = 0, maxErr = 0, medianMs = 0, firstMs = 0, textureMiB = 0, peakRssMiB = 0;
};

struct RenderDataset {
  std::string name;
  Volume volume;
  TransferFunction tf;
};

// RGB error with both images clamped to [0, 1].
std::pair<double, double> imageError(const Image& a, const Image& b) {
  double sum = 0, mx = 0;
  std::size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c, ++n) {
        const double d =
            std::clamp(a.at(x, y, c), 0.0f, 1.0f) - std::clamp(b.at(x, y, c), 0.0f, 1.0f);
        sum += d * d;
        mx = std::max(mx, std::abs(d));
      }
  return {std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1))), mx};
}

// Orbit view at azimuth 30°, elevation 20°, 30° field of view; the volume fills about two
// thirds of the image.
Camera benchCamera(const Volume& v, int size) {
  const auto box = v.worldBounds();
  const glm::dvec3 centre = 0.5 * (box[0] + box[1]);
  const double extent = glm::length(box[1] - box[0]) / std::sqrt(3.0);
  return orbitCamera(centre, 2.5 * extent, 30.0, 20.0, 30.0, size, size);
}

// DVR: pre/post × shading at 1 and 2 slices per voxel (the default), and 4 per voxel for the
// plain post-classified case; the other modes at 1 and 2 per voxel. --quick: the default only.
std::vector<Setting> settingsGrid(bool quick) {
  std::vector<Setting> g;
  const std::vector<double> steps = quick ? std::vector<double>{0.5} : std::vector{1.0, 0.5};
  for (auto cls : {Classification::kPost, Classification::kPre})
    for (bool shade : {false, true})
      for (double step : steps) g.push_back({CompositeMode::kDvr, cls, shade, step});
  if (!quick) g.insert(g.begin() + 2, {CompositeMode::kDvr, Classification::kPost, false, 0.25});
  for (auto mode : {CompositeMode::kMip, CompositeMode::kMinip, CompositeMode::kAdditive})
    for (double step : quick ? std::vector<double>{0.5} : std::vector{1.0, 0.5})
      g.push_back({mode, Classification::kPost, false, step});
  return g;
}

RenderSettings toSettings(const Setting& s) {
  RenderSettings r;
  r.mode = s.mode;
  r.classification = s.cls;
  r.shading = s.shading;
  r.sampleStep = s.step;
  return r;
}

// Reference images: the ray caster at 1/8-voxel steps without early termination, one per
// mode, classification and shading.
using RefKey = std::tuple<int, int, bool>;
RefKey keyOf(const Setting& s) {
  return {static_cast<int>(s.mode), static_cast<int>(s.cls), s.shading};
}

Result<Image> reference(const RayCaster& rc, const Camera& cam, const Setting& s,
                        std::map<RefKey, Image>& cache) {
  if (auto it = cache.find(keyOf(s)); it != cache.end()) return it->second;
  RenderSettings r = toSettings(s);
  r.sampleStep = 0.125;
  r.terminationOpacity = 1.0;
  auto img = rc.render(cam, r);
  if (img) cache.emplace(keyOf(s), *img);
  return img;
}

// Renders `frames` times: the median of all (the first, which builds what the setting needs,
// is also reported on its own) and the first image.
template <class F>
Result<std::pair<Image, RenderRow>> timeFrames(int frames, F&& renderOnce) {
  RenderRow row;
  std::vector<double> ms;
  Image first;
  for (int i = 0; i < frames; ++i) {
    const auto t = Clock::now();
    auto img = renderOnce();
    if (!img) return std::unexpected(img.error());
    ms.push_back(msSince(t));
    if (i == 0) first = std::move(*img);
  }
  row.firstMs = ms.front();
  row.medianMs = median(ms);
  return std::pair{std::move(first), row};
}

void progress(const RenderRow& r) {
  std::fprintf(stderr, "bench render: %s %s %s %s shading %s step %g: %.1f ms\n", r.dataset.c_str(),
               r.method.c_str(), std::string(toString(r.setting.mode)).c_str(),
               std::string(toString(r.setting.cls)).c_str(), r.setting.shading ? "on" : "off",
               r.setting.step, r.medianMs);
}

Result<void> benchDataset(const RenderDataset& ds, const RenderOpts& o,
                          std::vector<RenderRow>& rows) {
  const Camera cam = benchCamera(ds.volume, o.size);
  RayCaster rc(ds.volume, ds.tf);
  std::map<RefKey, Image> refs;
  auto stack = gl::TextureStackRenderer::create(ds.volume, ds.tf);
  if (!stack) return std::unexpected(stack.error());
  // One texture-stack row: the setting timed, its error against the reference.
  auto stackRow = [&](gl::TextureStackRenderer& r, const Setting& s,
                      const std::string& method) -> Result<void> {
    auto ref = reference(rc, cam, s, refs);
    if (!ref) return std::unexpected(ref.error());
    const RenderSettings rs = toSettings(s);
    auto res = timeFrames(o.frames, [&] { return r.render(cam, rs); });
    if (!res) return std::unexpected(res.error());
    RenderRow row = res->second;
    row.dataset = ds.name;
    row.method = method;
    row.setting = s;
    row.slices = r.lastSliceCount();
    std::tie(row.rmse, row.maxErr) = imageError(res->first, *ref);
    row.textureMiB = static_cast<double>(r.textureBytes()) / (1 << 20);
    row.peakRssMiB = peakRssMiB();
    progress(row);
    rows.push_back(row);
    return {};
  };
  for (const Setting& s : settingsGrid(o.quick))
    if (auto ok = stackRow(*stack, s, "stack-gl"); !ok) return ok;
  // The default setting again through bricks (a volume larger than the GL limits is drawn this
  // way): the error against the same reference, and the cost of the bricks.
  const Dims& d = ds.volume.dims();
  const int limit =
      o.brickLimit >= 0 ? o.brickLimit : static_cast<int>(std::max({d[0], d[1], d[2]}) / 2 + 1);
  if (limit >= 2) {
    auto bricked = gl::TextureStackRenderer::create(ds.volume, ds.tf, gl::StackOptions{limit});
    if (!bricked) return std::unexpected(bricked.error());
    const Setting s{CompositeMode::kDvr, Classification::kPost, false, 0.5};
    const std::string method = strf("stack-gl-bricks-%d", bricked->brickLimit());
    if (auto ok = stackRow(*bricked, s, method); !ok) return ok;
  }
  // The CPU ray caster at its default step (½ voxel, early termination at 0.99) per reference.
  for (const auto& [key, ref] : refs) {
    const Setting s{static_cast<CompositeMode>(std::get<0>(key)),
                    static_cast<Classification>(std::get<1>(key)), std::get<2>(key), 0.5};
    const RenderSettings rs = toSettings(s);
    auto res = timeFrames(o.frames, [&] { return rc.render(cam, rs); });
    if (!res) return std::unexpected(res.error());
    RenderRow row = res->second;
    row.dataset = ds.name;
    row.method = "raycast-cpu";
    row.setting = s;
    std::tie(row.rmse, row.maxErr) = imageError(res->first, ref);
    row.textureMiB = static_cast<double>(rc.extraBytes()) / (1 << 20);
    row.peakRssMiB = peakRssMiB();
    progress(row);
    rows.push_back(row);
  }
  return {};
}

// The CT transfer function of the bench: bone and soft tissue of CThead (stored CT numbers
// 0 .. ~3270, air near 0, soft tissue near 1100, bone from ~1400).
TransferFunction ctheadTf() {
  return TransferFunction(
      {{900, {0.85, 0.45, 0.35}}, {1300, {0.95, 0.92, 0.85}}, {2500, glm::dvec3(1)}},
      {{900, 0.0}, {1050, 0.02}, {1300, 0.1}, {1800, 0.6}, {3000, 0.8}});
}

Result<std::vector<RenderDataset>> loadRenderDatasets(const RenderOpts& o) {
  std::vector<RenderDataset> out;
  if (o.phantomSize > 0) {
    auto ph = makeHeadPhantom({o.phantomSize, o.phantomSize, o.phantomSize});
    if (!ph) return std::unexpected(ph.error());
    auto tf = TransferFunction::preset("phantom");
    if (!tf) return std::unexpected(tf.error());
    out.push_back({strf("phantom-%d", o.phantomSize), std::move(ph->volume), *tf});
  }
  std::string ctPath = o.ct;
  if (ctPath.empty()) return out;
  if (ctPath == "auto") {
    const std::string dir = sharedDataDir(o.data);
    if (dir.empty()) {
      reportSkipped("render", "the CT rows (CThead)",
                    o.data.empty() ? "no ../shared/data beside the source tree or the current "
                                     "directory; give --data DIR or --ct VOLUME"
                                   : "--data " + o.data + " is not a folder");
      return out;
    }
    ctPath = dir + "/volumes/CThead";
  }
  LoadOptions lo;
  if (o.ctSpacing.size() == 3)
    lo.spacing = glm::dvec3(o.ctSpacing[0], o.ctSpacing[1], o.ctSpacing[2]);
  auto ct = openVolume(ctPath, lo);
  if (!ct && o.ctGiven) return std::unexpected(ct.error());
  if (!ct) {
    reportSkipped("render", "the CT rows", ct.error().str());
    return out;
  }
  Result<TransferFunction> ctTf = o.ctTf == "ct-cthead"       ? Result<TransferFunction>(ctheadTf())
                                  : o.ctTf.ends_with(".json") ? TransferFunction::load(o.ctTf)
                                                              : TransferFunction::preset(o.ctTf);
  if (!ctTf) return std::unexpected(ctTf.error());
  const Dims& d = ct->dims();
  out.push_back({strf("ct-%lldx%lldx%lld", static_cast<long long>(d[0]),
                      static_cast<long long>(d[1]), static_cast<long long>(d[2])),
                 std::move(*ct), *ctTf});
  return out;
}

std::string settingName(const RenderRow& r) {
  return r.method.starts_with("stack-gl") ? strf("slices %d", r.slices)
                                          : strf("step %.3g", r.setting.step);
}

void printRenderTable(const std::vector<RenderRow>& rows, const RenderOpts& o,
                      const std::string& device) {
  std::printf(
      "bench render: %d² output, error vs CPU ray caster at 1/8-voxel steps (RGB on [0,1])\n",
      o.size);
  std::printf("GL: %s; medians of %d frames (first_ms: the first, which builds stacks)\n",
              device.c_str(), o.frames);
  std::printf("%-18s %-18s %-8s %-5s %-5s %-12s %8s %8s %10s %10s %9s %9s\n", "dataset", "method",
              "mode", "class", "shade", "setting", "rmse", "max", "median_ms", "first_ms",
              "tex_MiB", "rss_MiB");
  for (const RenderRow& r : rows) {
    std::printf("%-18s %-18s %-8s %-5s %-5s %-12s %8.4f %8.4f %10.1f %10.1f %9.1f %9.1f\n",
                r.dataset.c_str(), r.method.c_str(), std::string(toString(r.setting.mode)).c_str(),
                std::string(toString(r.setting.cls)).c_str(), r.setting.shading ? "on" : "off",
                settingName(r).c_str(), r.rmse, r.maxErr, r.medianMs, r.firstMs, r.textureMiB,
                r.peakRssMiB);
  }
}

void printJson(const std::vector<RenderRow>& rows, const RenderOpts& o, const std::string& device) {
  nlohmann::json j;
  j["bench"] = "render";
  j["size"] = o.size;
  j["frames"] = o.frames;
  j["gl"] = device;
  j["reference"] = "raycast-cpu step 0.125, no early termination";
  j["rows"] = nlohmann::json::array();
  for (const RenderRow& r : rows) {
    j["rows"].push_back({{"dataset", r.dataset},
                         {"method", r.method},
                         {"mode", toString(r.setting.mode)},
                         {"classification", toString(r.setting.cls)},
                         {"shading", r.setting.shading},
                         {"sample_step", r.setting.step},
                         {"slices", r.slices},
                         {"rmse", r.rmse},
                         {"max_error", r.maxErr},
                         {"median_ms", r.medianMs},
                         {"first_ms", r.firstMs},
                         {"texture_mib", r.textureMiB},
                         {"peak_rss_mib", r.peakRssMiB}});
  }
  std::printf("%s\n", j.dump(2).c_str());
}

int runRenderBench(const RenderOpts& o) {
  if (o.size < 1 || o.size > 8192) return report(badUsage("--size must be in 1..8192").error());
  if (o.phantomSize < 0 || o.phantomSize > 1024) {
    return report(badUsage("--phantom-size must be in 0..1024").error());
  }
  if (o.frames < 1) return report(badUsage("--frames must be at least 1").error());
  auto ctx = gl::OffscreenContext::create(16, 16);
  if (!ctx) return report(ctx.error());
  auto datasets = loadRenderDatasets(o);
  if (!datasets) return report(datasets.error());
  std::vector<RenderRow> rows;
  for (const RenderDataset& ds : *datasets) {
    if (auto ok = benchDataset(ds, o, rows); !ok) return report(ok.error());
  }
  if (o.json) {
    printJson(rows, o, ctx->description());
  } else {
    printRenderTable(rows, o, ctx->description());
  }
  return 0;
}

}  // namespace

void registerRender(CLI::App& bench, Action& selected) {
  auto o = std::make_shared<RenderOpts>();
  CLI::App* sub = bench.add_subcommand(
      "render",
      "texture stack (GL) and CPU ray caster: error vs the 1/8-voxel ray caster "
      "beside median ms per frame and memory");
  sub->add_option("--size", o->size, "output width and height in pixels")
      ->check(integerIn(8, 8192))
      ->capture_default_str();
  sub->add_option("--phantom-size", o->phantomSize, "head phantom edge in voxels (0: none)")
      ->check(integerIn(0, 1024))
      ->capture_default_str();
  CLI::Option* ct =
      sub->add_option("--ct", o->ct,
                      "real CT volume (any `depthcue info` source; auto: volumes/CThead of the "
                      "shared data folder); empty: none")
          ->capture_default_str();
  sub->add_option("--data", o->data,
                  "shared data folder for --ct auto (default: ../shared/data beside the source "
                  "tree, else from the current directory)");
  sub->add_option("--ct-spacing", o->ctSpacing, "voxel spacing X,Y,Z of the CT (raw slices)")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(1e-6, 1e6));
  sub->add_option("--ct-tf", o->ctTf, "CT transfer function: ct-cthead, a preset or FILE.json")
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "frames per setting; the median is reported")
      ->check(integerIn(1, 1000))
      ->capture_default_str();
  sub->add_option("--brick-limit", o->brickLimit,
                  "brick side of the bricked row (default: half the largest dimension; 0: no row)")
      ->check(CLI::Range(0, 1 << 16));
  sub->add_flag("--quick", o->quick, "one sampling setting per mode");
  sub->add_flag("--json", o->json, "JSON instead of a table");
  sub->callback([o, ct, &selected] {
    o->ctGiven = ct->count() > 0 && !o->ct.empty() && o->ct != "auto";
    selected = [o] { return runRenderBench(*o); };
  });
}

}  // namespace dc::study::cli::bench
