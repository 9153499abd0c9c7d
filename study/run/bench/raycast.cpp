// depthcue bench raycast: the CPU ray caster's error against its own 1/8-voxel reference
// beside the median run time and peak memory, per step, shading and image coverage, on the
// head phantom (8-bit, as in the VTK comparison) and a real CT when one can be read; rows per
// march (scalar, AVX2 packets) and thread count, and with --grid the cost growth over volume
// and image sizes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/run/bench/bench.h"
#include "study/run/option_checks.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"
#include "volume/image_compare.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"
#include "volume/volume_io.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
namespace {

constexpr double kAzimuth = 30.0, kElevation = 20.0, kFov = 30.0;

struct BenchOpts {
  std::vector<int> sizes{256};
  std::vector<int> widths{512};
  int frames = 5;
  std::vector<int> threads{2};
  std::vector<std::string> isas{std::string(toString(defaultRayIsa()))};
  std::vector<double> steps{1.0, 0.5, 0.25};
  double refStep = 0.125;
  std::vector<std::string> shading{"off", "on"};
  bool grid = false;
  std::string ct = "auto";
  std::string data;  // --data: the shared data folder (empty: sharedDataDir's search)
  std::string exportDir;
  bool json = false;
};

// --grid: the cost growth table (issue 16 item 3) at one step against a 1/4-voxel reference.
void applyGrid(BenchOpts& o) {
  o.sizes = {128, 256, 512};
  o.widths = {256, 512, 1024};
  o.steps = {1.0};
  o.refStep = 0.25;
  o.frames = std::min(o.frames, 3);
}

struct Dataset {
  std::string name;
  Volume volume;
  TransferFunction tf;
};

struct Row {
  std::string dataset, coverage;
  bool shading;
  double step, rmse, max, ms, cpuMs, peakMiB;
  std::int64_t samples;
  int width = 0, threads = 0;
  std::string isa;
  double speedup = 1;  // the first march/thread combination's time over this row's
  double heldMiB = 0;  // what the row's render holds: voxels, caster tables, its image
};

// The head phantom re-quantised to 8 bits (HU = 3500/255·u8 − 1000), the VTK target's type.
Result<Volume> headU8(int n) {
  auto ph = makeHeadPhantom({n, n, n});
  if (!ph) return std::unexpected(ph.error());
  auto v = Volume::allocate(ph->volume.dims(), ScalarType::kU8, "head phantom");
  if (!v) return std::unexpected(v.error());
  const double slope = 3500.0 / 255.0;
  auto src = ph->volume.voxels<std::int16_t>();
  auto dst = v->voxels<std::uint8_t>();
  for (std::size_t i = 0; i < src.size(); ++i)
    dst[i] =
        static_cast<std::uint8_t>(std::clamp(std::lround((src[i] + 1000.0) / slope), 0L, 255L));
  v->setWorldFromVoxel(ph->volume.worldFromVoxel());
  v->setScaling({slope, -1000.0});
  return v;
}

std::vector<Dataset> loadDatasets(const BenchOpts& o, std::vector<std::string>& notes) {
  std::vector<Dataset> out;
  for (int size : o.sizes) {
    if (auto h = headU8(size)) {
      out.push_back({strf("head%d-u8", size), std::move(*h), *TransferFunction::preset("phantom")});
    } else {
      notes.push_back("head phantom: " + h.error().str());
    }
  }
  std::string ct = o.ct;
  if (ct.empty() || ct == "none") return out;
  if (ct == "auto") {
    const std::string dir = sharedDataDir(o.data);
    if (dir.empty()) {
      reportSkipped("raycast", "the real CT rows (CThead)",
                    o.data.empty() ? "no ../shared/data beside the source tree or the current "
                                     "directory; give --data DIR or --ct VOLUME"
                                   : "--data " + o.data + " is not a folder");
      notes.push_back("real CT skipped: no shared data folder");
      return out;
    }
    ct = dir + "/volumes/CThead";
  }
  if (!std::filesystem::exists(ct)) {
    reportSkipped("raycast", "the real CT rows", ct + " not found");
    notes.push_back(ct + ": not found; real CT skipped");
    return out;
  }
  // CThead is a raw slice series: its 1:1:2 aspect comes from the command line (README).
  LoadOptions opts;
  if (std::filesystem::path(ct).filename() == "CThead") opts.spacing = glm::dvec3(1, 1, 2);
  auto v = openVolume(ct, opts);
  if (!v) {
    reportSkipped("raycast", "the real CT rows", v.error().str());
    notes.push_back("real CT skipped: " + v.error().str());
    return out;
  }
  // Unsigned CT numbers (air at 0, CThead's 0…3272) are HU + 1024: shift so the CT presets
  // classify them as they would Hounsfield units.
  // (Stored range computed here: Volume caches valueRange(), and setScaling does not reset it.)
  const auto [lo, hi] = visitVoxels(*v, [](auto vox) {
    const auto [a, b] = std::minmax_element(vox.begin(), vox.end());
    return std::pair<double, double>(*a, *b);
  });
  if (lo >= 0.0 && hi > 2000.0 && v->scaling().slope == 1.0 && v->scaling().intercept == 0.0) {
    v->setScaling({v->scaling().slope, -1024.0});
    notes.push_back(ct + ": values read as HU + 1024");
  }
  out.push_back({std::filesystem::path(ct).filename().string(), std::move(*v),
                 *TransferFunction::preset("ct-bone")});
  return out;
}

// The fraction of pixels whose rays meet the volume's bounding box.
double boxCoverage(const Volume& volume, const Camera& camera, int grid = 96) {
  const auto box = volume.worldBounds();
  int hit = 0;
  for (int j = 0; j < grid; ++j) {
    for (int i = 0; i < grid; ++i) {
      const Ray r =
          camera.rayThroughPixel((i + 0.5) * camera.width / grid, (j + 0.5) * camera.height / grid);
      double t0 = 0, t1 = 1e300;
      bool in = true;
      for (int a = 0; a < 3 && in; ++a) {
        if (r.direction[a] == 0.0) {
          in = r.origin[a] >= box[0][a] && r.origin[a] <= box[1][a];
          continue;
        }
        double ta = (box[0][a] - r.origin[a]) / r.direction[a];
        double tb = (box[1][a] - r.origin[a]) / r.direction[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        in = t1 > t0;
      }
      hit += in ? 1 : 0;
    }
  }
  return static_cast<double>(hit) / (grid * grid);
}

// A camera on the bench's orbit (azimuth 30°, elevation 20°, fov 30°) at the distance where
// the volume's bounding box covers the given fraction of the image.
Camera coverageCamera(const Volume& volume, double coverage, int width, int height) {
  const auto box = volume.worldBounds();
  const glm::dvec3 c = 0.5 * (box[0] + box[1]);
  const double r = 0.5 * glm::length(box[1] - box[0]);
  double lo = 0.8 * r, hi = 100.0 * r;  // coverage falls as the distance grows
  for (int it = 0; it < 40; ++it) {
    const double mid = std::sqrt(lo * hi);
    const Camera cam = orbitCamera(c, mid, kAzimuth, kElevation, kFov, width, height);
    (boxCoverage(volume, cam) > coverage ? lo : hi) = mid;
  }
  return orbitCamera(c, std::sqrt(lo * hi), kAzimuth, kElevation, kFov, width, height);
}

nlohmann::json tfJson(const TransferFunction& tf) {
  return nlohmann::json::parse(tf.toJson());
}

// Writes the raw voxels (little-endian, x fastest) and returns their description.
Result<nlohmann::json> exportVolume(const Dataset& d, const std::string& dir) {
  const std::string file = d.name + ".raw";
  std::ofstream f(std::filesystem::path(dir) / file, std::ios::binary);
  const auto bytes = d.volume.bytes();
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) return ioError(dir + "/" + file, "cannot write the exported volume");
  const glm::dvec3 sp = d.volume.spacing();
  const glm::dvec3 org(d.volume.worldFromVoxel()[3]);
  return nlohmann::json{{"file", file},
                        {"dims", {d.volume.dims()[0], d.volume.dims()[1], d.volume.dims()[2]}},
                        {"type", std::string(toString(d.volume.type()))},
                        {"spacing", {sp.x, sp.y, sp.z}},
                        {"origin", {org.x, org.y, org.z}},
                        {"slope", d.volume.scaling().slope},
                        {"intercept", d.volume.scaling().intercept},
                        {"tf", tfJson(d.tf)}};
}

Result<void> writeF32(const Image& im, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(im.pixels.data()),
          static_cast<std::streamsize>(im.pixels.size() * sizeof(float)));
  if (!f) return ioError(path, "cannot write the reference image");
  return {};
}

nlohmann::json cameraJson(const Volume& v, const Camera& cam) {
  const auto box = v.worldBounds();
  const glm::dvec3 c = 0.5 * (box[0] + box[1]), eye = cam.eyeWorld();
  return {{"position", {eye.x, eye.y, eye.z}},
          {"focal", {c.x, c.y, c.z}},
          {"up", {0.0, 1.0, 0.0}},
          {"fov", kFov},
          {"distance", glm::length(eye - c)}};
}

void printTable(const std::vector<Row>& rows, const BenchOpts& o) {
  std::printf(
      "CPU ray caster, median of %d frames; error vs %g-voxel reference on [0,1] RGB; "
      "x first: the first march/threads combination's time over the row's\n",
      o.frames, o.refStep);
  std::printf("%-14s %-5s %-5s %-5s %-6s %-3s %-6s %-9s %-9s %-10s %-9s %-7s %-9s %-9s %s\n",
              "dataset", "image", "cover", "shade", "isa", "thr", "step", "RMSE", "max",
              "median ms", "CPU ms", "x first", "peak MiB", "held MiB", "samples/ray");
  for (const Row& r : rows) {
    std::printf(
        "%-14s %-5d %-5s %-5s %-6s %-3d %-6g %-9.5f %-9.5f %-10.1f %-9.1f %-7.2f %-9.0f %-9.1f "
        "%lld\n",
        r.dataset.c_str(), r.width, r.coverage.c_str(), r.shading ? "on" : "off", r.isa.c_str(),
        r.threads, r.step, r.rmse, r.max, r.ms, r.cpuMs, r.speedup, r.peakMiB, r.heldMiB,
        static_cast<long long>(r.samples));
  }
}

// Renders one case: the reference, then each step timed over o.frames frames for every
// march and thread count asked for.
Result<void> benchCase(const Dataset& d, RayCaster& rc, const Camera& cam, double cov, bool shading,
                       const BenchOpts& o, std::vector<Row>& rows, nlohmann::json& exportCases) {
  const std::string covName = cov < 0.5 ? "1/5" : "2/3";
  const int maxThreads = *std::max_element(o.threads.begin(), o.threads.end());
  RenderSettings s;
  s.shading = shading;
  s.threads = maxThreads;
  s.sampleStep = o.refStep;
  s.terminationOpacity = 1.0;
  RenderStats st;
  rc.setIsa(defaultRayIsa());
  auto ref = rc.render(cam, s, {}, &st);
  if (!ref) return std::unexpected(ref.error());
  // The process's peak covers every dataset loaded up front; this is the row's own share.
  const double heldMiB =
      static_cast<double>(d.volume.bytes().size() + rc.extraBytes() +
                          static_cast<std::size_t>(cam.width) * cam.height * 4 * sizeof(float)) /
      1048576.0;
  rows.push_back({d.name, covName, shading, o.refStep, 0, 0, st.milliseconds, st.cpuMilliseconds,
                  peakRssMiB(), st.samples / std::max<std::int64_t>(1, st.rays), cam.width,
                  maxThreads, std::string(toString(rc.isa()))});
  rows.back().heldMiB = heldMiB;
  s.terminationOpacity = RenderSettings{}.terminationOpacity;
  for (double step : o.steps) {
    s.sampleStep = step;
    double firstMs = 0;
    for (const std::string& isaName : o.isas) {
      rc.setIsa(*parseRayIsa(isaName));
      for (int threads : o.threads) {
        s.threads = threads;
        std::vector<double> ms, cpu;
        Result<Image> im = Image{};
        for (int f = 0; f < o.frames; ++f) {
          im = rc.render(cam, s, {}, &st);
          if (!im) return std::unexpected(im.error());
          ms.push_back(st.milliseconds);
          cpu.push_back(st.cpuMilliseconds);
        }
        auto e = compareRgb(*im, *ref);
        if (!e) return std::unexpected(e.error());
        const double median = upperMedian(ms);
        if (firstMs == 0) firstMs = median;
        rows.push_back({d.name, covName, shading, step, e->rmse, e->max, median, upperMedian(cpu),
                        peakRssMiB(), st.samples / std::max<std::int64_t>(1, st.rays), cam.width,
                        threads, isaName, median > 0 ? firstMs / median : 0.0});
        rows.back().heldMiB = heldMiB;
      }
    }
  }
  if (!o.exportDir.empty()) {
    const std::string file =
        strf("ref_%s_%s_%s.f32", d.name.c_str(), cov < 0.5 ? "fifth" : "twothirds",
             shading ? "shaded" : "unshaded");
    if (auto w = writeF32(*ref, (std::filesystem::path(o.exportDir) / file).string()); !w) return w;
    exportCases.push_back({{"coverage", covName},
                           {"shading", shading},
                           {"reference", file},
                           {"camera", cameraJson(d.volume, cam)}});
  }
  return {};
}

int runBench(BenchOpts o) {
  if (o.grid) applyGrid(o);
  const auto bad = [](auto pred, const auto& v) {
    return v.empty() || std::any_of(v.begin(), v.end(), pred);
  };
  if (bad([](int n) { return n < 2 || n > 2048; }, o.sizes) ||
      bad([](int n) { return n < 8 || n > 8192; }, o.widths) || o.frames < 1 ||
      bad([](int n) { return n < 0 || n > 256; }, o.threads) || o.steps.empty() ||
      !(o.refStep > 0.0))
    return report(
        badUsage("bench raycast: --size in [2, 2048], --width in [8, 8192], --frames ≥ 1, "
                 "--threads in [0, 256], --steps and --ref-step > 0")
            .error());
  for (const std::string& isa : o.isas) {
    const auto parsed = parseRayIsa(isa);
    if (!parsed)
      return report(
          badUsage(strf("bench raycast: --isa: unknown march '%s' (scalar, avx2)", isa.c_str()))
              .error());
    if (!isaSupported(*parsed))
      return report(
          badUsage(strf("bench raycast: --isa: this CPU cannot run '%s'", isa.c_str())).error());
  }
  for (const std::string& sh : o.shading) {
    if (sh != "off" && sh != "on")
      return report(
          badUsage(strf("bench raycast: --shading: '%s' is not off or on", sh.c_str())).error());
  }
  std::vector<std::string> notes;
  std::vector<Dataset> data = loadDatasets(o, notes);
  if (!o.exportDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.exportDir, ec);
    if (ec) return report(ioError(o.exportDir, "cannot create folder: " + ec.message()).error());
  }
  std::vector<Row> rows;
  nlohmann::json scene{{"width", o.widths.front()},
                       {"height", o.widths.front()},
                       {"threads", o.threads.front()},
                       {"frames", o.frames},
                       {"steps", o.steps},
                       {"reference_step", o.refStep},
                       {"phong",
                        {{"ambient", PhongParams{}.ambient},
                         {"diffuse", PhongParams{}.diffuse},
                         {"specular", PhongParams{}.specular},
                         {"shininess", PhongParams{}.shininess}}},
                       {"datasets", nlohmann::json::array()}};
  Progress progress(
      "bench raycast",
      static_cast<int>(data.size() * o.widths.size()) * 2 * static_cast<int>(o.shading.size()),
      !progressQuiet());
  for (const Dataset& d : data) {
    RayCaster rc(d.volume, d.tf, o.threads.front());
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t w = 0; w < o.widths.size(); ++w) {
      for (double cov : {0.2, 2.0 / 3.0}) {
        const Camera cam = coverageCamera(d.volume, cov, o.widths[w], o.widths[w]);
        for (bool shading : {false, true}) {
          if (std::find(o.shading.begin(), o.shading.end(), shading ? "on" : "off") ==
              o.shading.end())
            continue;
          nlohmann::json others = nlohmann::json::array();  // --export takes the first width
          nlohmann::json& exported = w == 0 ? cases : others;
          if (auto ok = benchCase(d, rc, cam, cov, shading, o, rows, exported); !ok)
            return report(ok.error());
          progress.step(strf("%s %d px coverage %.2f%s", d.name.c_str(), o.widths[w], cov,
                             shading ? " shaded" : ""));
        }
      }
    }
    if (!o.exportDir.empty()) {
      auto v = exportVolume(d, o.exportDir);
      if (!v) return report(v.error());
      (*v)["name"] = d.name;
      (*v)["cases"] = cases;
      scene["datasets"].push_back(*v);
    }
  }
  if (!o.exportDir.empty()) {
    std::ofstream f(std::filesystem::path(o.exportDir) / "scene.json");
    f << scene.dump(2) << "\n";
    if (!f) return report(ioError(o.exportDir + "/scene.json", "cannot write").error());
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const Row& r : rows)
      j.push_back({{"dataset", r.dataset},
                   {"coverage", r.coverage},
                   {"shading", r.shading},
                   {"step", r.step},
                   {"rmse", r.rmse},
                   {"max", r.max},
                   {"median_ms", r.ms},
                   {"cpu_ms", r.cpuMs},
                   {"peak_mib", r.peakMiB},
                   {"held_mib", r.heldMiB},
                   {"samples_per_ray", r.samples},
                   {"width", r.width},
                   {"threads", r.threads},
                   {"isa", r.isa},
                   {"speedup", r.speedup},
                   {"reference", r.step == o.refStep && r.rmse == 0 && r.max == 0}});
    std::printf("%s\n", nlohmann::json{{"rows", j}, {"notes", notes}}.dump(2).c_str());
  } else {
    printTable(rows, o);
    for (const auto& n : notes) std::printf("note: %s\n", n.c_str());
  }
  return 0;
}

}  // namespace

void registerRaycast(CLI::App& bench, Action& selected) {
  auto o = std::make_shared<BenchOpts>();
  CLI::App* sub = bench.add_subcommand(
      "raycast", "CPU ray caster: error vs 1/8-voxel reference, median ms, peak memory");
  sub->add_option("--size", o->sizes, "head phantom edges (voxels), comma-separated")
      ->delimiter(',')
      ->check(integerIn(2, 1024))
      ->capture_default_str();
  sub->add_option("--width", o->widths, "image edges (pixels), comma-separated")
      ->delimiter(',')
      ->check(integerIn(8, 8192))
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "timed frames per setting")
      ->check(integerIn(1, 1000))
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "worker thread counts, comma-separated (0: all)")
      ->delimiter(',')
      ->check(integerIn(0, 1024))
      ->capture_default_str();
  sub->add_option("--isa", o->isas, "ray marches to time, comma-separated: scalar, avx2")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--steps", o->steps, "sample steps in voxels")
      ->delimiter(',')
      ->check(realIn(0.01, 16));
  sub->add_option("--ref-step", o->refStep, "reference sample step in voxels")
      ->check(realIn(0.01, 16))
      ->capture_default_str();
  sub->add_option("--shading", o->shading, "shading cases, comma-separated: off, on")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_flag("--grid", o->grid,
                "cost growth: sizes 128,256,512 x images 256,512,1024, step 1 against a "
                "1/4-voxel reference, at most 3 frames");
  sub->add_option("--ct", o->ct,
                  "real CT volume (auto: volumes/CThead of the shared data folder; none)")
      ->capture_default_str();
  sub->add_option("--data", o->data,
                  "shared data folder for --ct auto (default: ../shared/data beside the source "
                  "tree, else from the current directory)");
  sub->add_option("--export", o->exportDir,
                  "write raw volumes, references and scene.json for tests/bench/vtk_raycast.py");
  sub->add_flag("--json", o->json, "JSON instead of a table");
  sub->callback([o, &selected] { selected = [o] { return runBench(*o); }; });
}

}  // namespace dc::study::cli::bench
