// depthcue xray drr: radiographs from a volume in the LODOX geometry (bench drr measures its
// step size: bench/drr.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/run/commands.h"
#include "study/run/option_checks.h"
#include "study/run/volume_source.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"
#include "volume/data_units.h"
#include "volume/volume_io.h"
#include "xray/drr.h"

namespace dc::study::cli {
using namespace dc::volume;
using namespace dc::xray;
namespace {

struct DrrOpts {
  std::string source, geometry, out, sequence, attenuation = "auto", mode = "density", depth;
  std::string window = "auto";
  double theta = 0, step = 0.5, scale = 0.25;
  int binning = 1, threads = 0, widthPx = 512;
  std::vector<double> place;
  SourceGeometry sourceGeometry;  // --spacing, --orientation
  bool quiet = false;
};

// "FROM:TO:STEP" → angles.
Result<std::vector<double>> parseSequence(const std::string& text) {
  double a = 0, b = 0, s = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &a, &b, &s, &tail) != 3)
    return badUsage("--sequence must be FROM:TO:STEP in degrees, not \"" + text + "\"");
  return angleRange(a, b, s);
}

Result<PixelDepth> parseDepth(const std::string& depth, const std::string& out) {
  std::string ext = std::filesystem::path(out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (depth.empty()) return ext == ".exr" ? PixelDepth::kF32 : PixelDepth::kU16;
  if (depth == "8") return PixelDepth::kU8;
  if (depth == "16") return PixelDepth::kU16;
  if (depth == "float") return PixelDepth::kF32;
  return badUsage("--depth must be 8, 16 or float, not \"" + depth + "\"");
}

// The i-th frame's file: OUT itself for one frame, else STEM_000.EXT, STEM_001.EXT, ...
std::string frameFile(const std::string& out, std::size_t i, std::size_t n) {
  if (n == 1) return out;
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + strf("_%03zu", i) + p.extension().string()))
      .string();
}

// --window: auto (percentiles of the object's pixels; in line-integral mode none), none or
// LO,HI.
struct WindowChoice {
  bool apply = true, automatic = true;
  RadiographWindow window;
};
Result<WindowChoice> parseWindow(const std::string& text, RadiographMode mode) {
  if (text == "auto") return WindowChoice{mode != RadiographMode::kLineIntegral, true, {}};
  if (text == "none") return WindowChoice{false, false, {}};
  double lo = 0, hi = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &lo, &hi, &tail) != 2 || !std::isfinite(lo) ||
      !std::isfinite(hi) || !(lo < hi))
    return badUsage("--window must be auto, none or LO,HI with LO < HI, not \"" + text + "\"");
  return WindowChoice{true, false, {lo, hi, false}};
}

int runDrr(const DrrOpts& o) {
  setLoadProgress(!o.quiet);
  auto vol = openSource(o.source, o.sourceGeometry);
  if (!vol) return report(vol.error());
  if (auto ok = requireFiniteVoxel(*vol, o.source); !ok) return report(ok.error());
  Result<ScannerGeometry> g =
      o.geometry.empty() ? fitGeometryToVolume(*vol, ScannerGeometry::statscan(), o.widthPx)
                         : loadGeometry(o.geometry);
  if (!g) return report(g.error());
  if (o.binning < 1) return report(badUsage("--binning must be at least 1").error());
  const ScannerGeometry geometry = g->binned(o.binning);
  DrrOptions opts;
  opts.stepVoxels = o.step;
  opts.threads = o.threads;
  if (o.place.size() == 3) opts.volumeCentreMm = glm::dvec3(o.place[0], o.place[1], o.place[2]);
  auto att = parseAttenuation(o.attenuation);
  if (!att) return report(att.error());
  opts.attenuation = *att;
  auto mode = parseRadiographMode(o.mode);
  if (!mode) return report(mode.error());
  auto depth = parseDepth(o.depth, o.out);
  if (!depth) return report(depth.error());
  auto angles = o.sequence.empty() ? Result<std::vector<double>>(std::vector<double>{o.theta})
                                   : parseSequence(o.sequence);
  if (!angles) return report(angles.error());
  for (double theta : *angles) {
    if (auto ok = checkGantryAngle(theta, geometry.gantryMinDeg, geometry.gantryMaxDeg,
                                   o.sequence.empty() ? "--theta" : "--sequence");
        !ok)
      return report(ok.error());
  }
  auto window = parseWindow(o.window, *mode);
  if (!window) return report(window.error());
  const DataUnits units = detectDataUnits(*vol);
  noteOnSuccess("[units] " + o.source + ": " + describe(units));
  opts.attenuation = resolveAttenuation(opts.attenuation, units);
  noteOnSuccess("[drr] attenuation: " + describe(opts.attenuation));
  auto renderer = DrrRenderer::create(*vol, geometry, opts);
  if (!renderer) return report(renderer.error());
  const auto dir = std::filesystem::path(o.out).parent_path();
  std::error_code ec;
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (ec) return report(ioError(dir.string(), "cannot create the output folder").error());
  std::vector<Image> lineIntegrals, radiographs;
  // A sequence of many angles takes a while: a line per radiograph on stderr (stdout is JSON).
  Progress progress("xray drr", static_cast<int>(angles->size()), !o.quiet && angles->size() > 1);
  for (double theta : *angles) {
    lineIntegrals.push_back(renderer->render(theta));
    radiographs.push_back(radiographFromLineIntegral(lineIntegrals.back(), *mode, o.scale));
    progress.step(strf("radiograph at %g°", theta));
  }
  progress.finish();
  std::vector<const Image*> all;
  for (const Image& r : radiographs) all.push_back(&r);
  const RadiographWindow win =
      window->automatic ? defaultRadiographWindow(all, *mode) : window->window;
  if (win.degenerate)
    std::fprintf(stderr,
                 "[drr] warning: %s: the radiographs are one grey (no contrast in the object; "
                 "check --attenuation)\n",
                 o.source.c_str());
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t i = 0; i < angles->size(); ++i) {
    const std::string file = frameFile(o.out, i, angles->size());
    Image shown = std::move(radiographs[i]);
    if (window->apply)
      for (float& p : shown.pixels)
        p = static_cast<float>(std::clamp((p - win.lo) / (win.hi - win.lo), 0.0, 1.0));
    if (auto w = writeImage(file, shown, *depth); !w) return report(w.error());
    const auto& li = lineIntegrals[i].pixels;
    const float mx = li.empty() ? 0.0f : *std::max_element(li.begin(), li.end());
    frames.push_back({{"theta_deg", (*angles)[i]}, {"file", file}, {"max_line_integral", mx}});
  }
  // Where the volume sits, so that its features can be projected into these frames.
  const glm::dmat4 toScanner = scannerFromWorld(*vol, geometry, opts);
  const glm::dvec3 shift(toScanner[3]);
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    rows.push_back({toScanner[0][r], toScanner[1][r], toScanner[2][r], toScanner[3][r]});
  nlohmann::json j{{"source", o.source},
                   {"geometry", toJson(geometry)},
                   {"scanner_from_world_offset_mm", {shift.x, shift.y, shift.z}},
                   {"scanner_from_world", rows},
                   {"attenuation", describe(opts.attenuation)},
                   {"data_units", toJson(units)},
                   {"frames", frames}};
  if (window->apply) j["window"] = {win.lo, win.hi};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

}  // namespace

void registerXrayDrr(CLI::App& xray, Action& selected) {
  auto o = std::make_shared<DrrOpts>();
  CLI::App* sub = xray.add_subcommand("drr",
                                      "radiographs synthesised from a volume "
                                      "(Beer-Lambert line integrals along fan rays)");
  sub->add_option("source", o->source, "volume file, folder or phantom:head[:N]")->required();
  addGeometryOptions(sub, o->sourceGeometry);
  sub->add_option("--geometry", o->geometry,
                  "scanner geometry JSON (default: Statscan distances, a detector fitted to "
                  "the volume)");
  sub->add_option("--width-px", o->widthPx, "columns of the fitted detector (no --geometry)")
      ->check(CLI::Range(1, 16384));
  sub->add_option("--theta", o->theta, "gantry angle in degrees (within the geometry's range)")
      ->check(realIn(-180, 180));
  sub->add_option("--sequence", o->sequence, "FROM:TO:STEP degrees: one file per angle");
  sub->add_option("--out", o->out, "image file (.png/.tif: 16-bit, .exr: float)")->required();
  sub->add_option("--step", o->step, "sample spacing along rays, in voxels")
      ->check(realIn(0.01, 16));
  sub->add_option("--attenuation", o->attenuation,
                  "auto[:MU_WATER_PER_MM] (from the data's units: HU, CT mapped to HU, other "
                  "data with its body median as water), hu[:MU_WATER_PER_MM] (mu = mu_w(1 + "
                  "HU/1000), mu_w 0.02/mm: water at 60 keV) or linear[:SCALE_PER_MM]")
      ->capture_default_str();
  sub->add_option("--window", o->window,
                  "radiograph values shown black..white: auto (percentiles 30 and 99.8 of the "
                  "object's pixels; none in line-integral mode), none or LO,HI")
      ->capture_default_str();
  sub->add_option("--mode", o->mode,
                  "density (L through the window, as digital radiographs are shown; the default), "
                  "attenuation (1-exp(-L)), transmission (exp(-L)) or line-integral (scale * L)");
  sub->add_option("--scale", o->scale, "line-integral mode: file value = scale * integral")
      ->check(realIn(0, 1e6, Ends::kOpenLow));
  sub->add_option("--depth", o->depth, "8, 16 or float (default: 16, float for .exr)");
  sub->add_option("--binning", o->binning, "bin NxN detector pixels into one")
      ->check(integerIn(1, 64));
  sub->add_option("--place", o->place,
                  "X,Y,Z mm: the volume centre in the scanner frame "
                  "(default: the centre of rotation)")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(-1e5, 1e5));
  sub->add_option("--threads", o->threads, "worker threads (0: all cores)")
      ->check(integerIn(0, 1024));
  sub->add_flag("--quiet", o->quiet, "no progress lines for a --sequence");
  sub->callback([o, &selected] { selected = [o] { return runDrr(*o); }; });
}

}  // namespace dc::study::cli
