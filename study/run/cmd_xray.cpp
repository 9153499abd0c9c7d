// depthcue xray project|triangulate|plan|drr: the LODOX tools.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/run/commands.h"
#include "study/run/option_checks.h"
#include "study/run/volume_source.h"
#include "volume/base/format.h"
#include "volume/volume_io.h"
#include "xray/drr.h"
#include "xray/image_sequence.h"
#include "xray/lodox_projection.h"
#include "xray/stereo_plan.h"

namespace dc::study::cli {
using namespace dc::volume;
using namespace dc::xray;
namespace {

nlohmann::json vec(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}
nlohmann::json vec(const glm::dvec2& v) {
  return {v.x, v.y};
}

// --geometry FILE, or the Statscan defaults when none is given.
Result<ScannerGeometry> geometryOrDefault(const std::string& path) {
  if (path.empty()) return ScannerGeometry::statscan();
  return loadGeometry(path);
}

// "THETA:U,V" → a view.
Result<View> parseView(const std::string& text) {
  View v;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf,%lf%c", &v.thetaDeg, &v.pixel.x, &v.pixel.y, &tail) != 3)
    return badUsage("--view must be THETA:U,V (degrees, then image pixels), not \"" + text + "\"");
  if (!std::isfinite(v.pixel.x) || !std::isfinite(v.pixel.y) || std::abs(v.pixel.x) > 1e7 ||
      std::abs(v.pixel.y) > 1e7)
    return badUsage("--view " + text + ": the pixel position must be finite, within ±1e7");
  return v;
}

void printJson(const nlohmann::json& j) {
  std::printf("%s\n", j.dump(2).c_str());
}

void registerProject(CLI::App& xray, Action& selected) {
  struct Opts {
    std::string geometry, units = "mm";
    double theta = 0;
    std::vector<double> point;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = xray.add_subcommand("project",
                                      "project a scanner-frame point at a gantry "
                                      "angle (seed 004 eq. 24-25); prints JSON");
  sub->add_option("--geometry", o->geometry, "scanner geometry JSON (default: Statscan-like)");
  sub->add_option("--theta", o->theta, "gantry angle in degrees (within the geometry's range)")
      ->check(realIn(-180, 180))
      ->required();
  sub->add_option("--point", o->point, "X,Y,Z in the scanner frame")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(-1e7, 1e7))
      ->required();
  sub->add_option("--units", o->units, "units of --point: mm or px")
      ->check(CLI::IsMember({"mm", "px"}));
  sub->callback([o, &selected] {
    selected = [o] {
      auto g = geometryOrDefault(o->geometry);
      if (!g) return report(g.error());
      if (auto ok = checkGantryAngle(o->theta, g->gantryMinDeg, g->gantryMaxDeg, "--theta"); !ok)
        return report(ok.error());
      glm::dvec3 p(o->point[0], o->point[1], o->point[2]);
      if (o->units == "px") p = g->mmFromPixel(p);
      auto pr = projectPoint(*g, o->theta, p);
      if (!pr) return report(pr.error());
      printJson({{"theta_deg", o->theta},
                 {"point_mm", vec(p)},
                 {"r_px", vec(pr->rPx)},
                 {"pixel", vec(pr->pixel)},
                 {"depth_px", pr->depthPx},
                 {"in_image", pr->inImage}});
      return 0;
    };
  });
}

void registerTriangulate(CLI::App& xray, Action& selected) {
  struct Opts {
    std::string geometry;
    std::vector<std::string> views;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = xray.add_subcommand("triangulate",
                                      "a 3D point from its image positions in "
                                      "two or more views; prints JSON");
  sub->add_option("--geometry", o->geometry, "scanner geometry JSON (default: Statscan-like)");
  sub->add_option("--view", o->views, "THETA:U,V (degrees; image pixels), two or more")->required();
  sub->callback([o, &selected] {
    selected = [o] {
      auto g = geometryOrDefault(o->geometry);
      if (!g) return report(g.error());
      std::vector<View> views;
      for (const auto& text : o->views) {
        auto v = parseView(text);
        if (!v) return report(v.error());
        if (auto ok =
                checkGantryAngle(v->thetaDeg, g->gantryMinDeg, g->gantryMaxDeg, "--view " + text);
            !ok)
          return report(ok.error());
        views.push_back(*v);
      }
      auto t = triangulate(*g, views);
      if (!t) return report(t.error());
      printJson({{"point_mm", vec(t->pointMm)},
                 {"point_px", vec(t->pointPx)},
                 {"residual_px", t->residualPx},
                 {"residual_xz_px", t->residualXzPx},
                 {"residual_y_px", t->residualYPx},
                 {"condition_number", t->conditionNumber},
                 {"views", views.size()}});
      return 0;
    };
  });
}

// The scanner-frame box of a volume placed as the DRR places it (centred on C).
Result<BoundingRegion> volumeRegion(const std::string& source, const SourceGeometry& geometry,
                                    const ScannerGeometry& g) {
  auto v = openSource(source, geometry);
  if (!v) return std::unexpected(v.error());
  const auto [lo, hi] = scannerBounds(*v, g, DrrOptions{});
  return BoundingRegion{lo, hi};
}

struct PlanOpts {
  std::string geometry, volume, direction = "auto";
  SourceGeometry sourceGeometry;  // --spacing, --orientation of --volume
  double theta = 0;
  std::vector<double> region;
  std::optional<double> parallaxPx, parallaxDeg;
  ParallaxBudget budget;
};

int runPlan(const PlanOpts& o) {
  auto g = geometryOrDefault(o.geometry);
  if (!g) return report(g.error());
  Result<BoundingRegion> box = badUsage("xray plan needs --region or --volume");
  if (o.region.size() == 6) {
    box = BoundingRegion{{o.region[0], o.region[1], o.region[2]},
                         {o.region[3], o.region[4], o.region[5]}};
  } else if (!o.volume.empty()) {
    box = volumeRegion(o.volume, o.sourceGeometry, *g);
  }
  if (!box) return report(box.error());
  ParallaxBudget b = o.budget;
  if (o.parallaxPx) {
    b.kind = ParallaxBudget::Kind::kImagePx;
    b.value = *o.parallaxPx;
  } else if (o.parallaxDeg) {
    b.value = *o.parallaxDeg;
  }
  const int dir = o.direction == "+" ? 1 : o.direction == "-" ? -1 : 0;
  auto plan = planStereoPair(*g, o.theta, *box, b, dir);
  if (!plan) return report(plan.error());
  nlohmann::json j{{"met", plan->met},
                   {"first_theta_deg", plan->firstThetaDeg},
                   {"second_theta_deg", plan->secondThetaDeg},
                   {"stereo_angle_deg", plan->stereoAngleDeg},
                   {"max_parallax_px", plan->maxParallaxPx},
                   {"target_parallax_px", plan->targetPx},
                   {"region_mm", {vec(box->loMm), vec(box->hiMm)}}};
  if (!plan->met) j["message"] = plan->message;
  printJson(j);
  if (!plan->met) return report(badInput("plan", plan->message).error());
  return 0;
}

void registerPlan(CLI::App& xray, Action& selected) {
  auto o = std::make_shared<PlanOpts>();
  CLI::App* sub = xray.add_subcommand(
      "plan", "the second scan angle whose largest parallax over a region meets a budget");
  sub->add_option("--geometry", o->geometry, "scanner geometry JSON (default: Statscan-like)");
  sub->add_option("--theta", o->theta, "first gantry angle in degrees")
      ->check(realIn(-180, 180))
      ->required();
  auto* region = sub->add_option("--region", o->region, "X0,Y0,Z0,X1,Y1,Z1 scanner mm box")
                     ->delimiter(',')
                     ->expected(6)
                     ->check(realIn(-1e7, 1e7));
  sub->add_option("--volume", o->volume,
                  "or: the box of a volume centred on the centre of "
                  "rotation (file or phantom:head[:N])")
      ->excludes(region);
  addGeometryOptions(sub, o->sourceGeometry);
  auto* px = sub->add_option("--parallax-px", o->parallaxPx, "budget in radiograph pixels")
                 ->check(realIn(0, 1e9, Ends::kOpenLow));
  sub->add_option("--parallax-deg", o->parallaxDeg, "budget as visual angle (default 1.5)")
      ->check(realIn(0, 90, Ends::kOpenLow))
      ->excludes(px);
  sub->add_option("--viewing-distance-mm", o->budget.viewingDistanceMm,
                  "eye to screen (default 700)")
      ->check(realIn(0, 1e5, Ends::kOpenLow));
  sub->add_option("--screen-pixel-mm", o->budget.screenPixelMm,
                  "size of a screen pixel (default 0.28)")
      ->check(realIn(0, 100, Ends::kOpenLow));
  sub->add_option("--display-scale", o->budget.screenPxPerImagePx,
                  "screen pixels per radiograph pixel (default 1)")
      ->check(realIn(0, 1000, Ends::kOpenLow));
  sub->add_option("--direction", o->direction, "+, - or auto")
      ->check(CLI::IsMember({"+", "-", "auto"}));
  sub->callback([o, &selected] { selected = [o] { return runPlan(*o); }; });
}

struct PrepareOpts {
  std::vector<std::string> files;
  std::string out, markers, align, angles;
  std::vector<int> crop;
  int median = 0, pairs = 0, reference = 0;
  bool pingPong = false;
};

// Crop, denoise and align as asked, in that order (the seed's preparation sub-system).
Result<std::optional<AlignReport>> prepareSequence(ImageSequence& seq, const PrepareOpts& o) {
  if (!o.markers.empty())
    if (auto ok = loadMarkers(seq, o.markers); !ok) return std::unexpected(ok.error());
  if (o.crop.size() == 4)
    if (auto ok = seq.crop(o.crop[0], o.crop[1], o.crop[2], o.crop[3]); !ok)
      return std::unexpected(ok.error());
  if (o.median > 0)
    if (auto ok = seq.medianDenoise(o.median); !ok) return std::unexpected(ok.error());
  if (o.align.empty()) return std::optional<AlignReport>{};
  auto report = seq.alignByMarkers(
      o.reference, o.align == "similarity" ? AlignModel::kSimilarity : AlignModel::kTranslation);
  if (!report) return std::unexpected(report.error());
  return std::optional<AlignReport>(*report);
}

int runPrepare(const PrepareOpts& o) {
  // The angles are checked before any file is read.
  double from = 0, step = 0;
  if (!o.angles.empty()) {
    char tail = 0;
    if (std::sscanf(o.angles.c_str(), "%lf:%lf%c", &from, &step, &tail) != 2)
      return report(badUsage("--angles must be FROM:STEP degrees").error());
    if (!std::isfinite(from) || !std::isfinite(step) || std::abs(from) > 180 ||
        std::abs(step) > 360)
      return report(badUsage("--angles " + o.angles +
                             ": FROM must lie in [-180, 180] and STEP in [-360, 360] degrees")
                        .error());
  }
  auto seq = ImageSequence::load(o.files);
  if (!seq) return report(seq.error());
  if (!o.angles.empty()) seq->setAngles(from, step);
  auto aligned = prepareSequence(*seq, o);
  if (!aligned) return report(aligned.error());
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) return report(ioError(o.out, "cannot create the output folder").error());
  nlohmann::json frames = nlohmann::json::array();
  for (int f = 0; f < seq->size(); ++f) {
    const std::string file = (std::filesystem::path(o.out) / strf("frame_%03d.png", f)).string();
    if (auto w = writeImage(file, seq->frame(f).image, PixelDepth::kU16); !w)
      return report(w.error());
    nlohmann::json fr{{"file", file}, {"source", seq->frame(f).source}};
    if (seq->frame(f).thetaDeg) fr["theta_deg"] = *seq->frame(f).thetaDeg;
    if (*aligned) fr["align_residual_px"] = (*aligned)->residualPx[f];
    frames.push_back(fr);
  }
  nlohmann::json j{
      {"frames", frames},
      {"animation", seq->animationOrder(o.pingPong ? Loop::kPingPong : Loop::kForward)},
      {"markers", markersToJson(*seq)}};
  if (o.pairs > 0) {
    auto pairs = seq->stereoPairs(o.pairs);
    if (!pairs) return report(pairs.error());
    for (const auto& p : *pairs) j["pairs"].push_back({p.left, p.right});
  }
  const std::string index = (std::filesystem::path(o.out) / "sequence.json").string();
  std::ofstream(index) << j.dump(2) << "\n";
  printJson(j);
  return 0;
}

void registerPrepare(CLI::App& xray, Action& selected) {
  auto o = std::make_shared<PrepareOpts>();
  CLI::App* sub = xray.add_subcommand(
      "prepare",
      "a sequence or pair from image files (PNG, TIFF, DICOM, 16-bit): crop, "
      "median, align by markers, stereo pairs; writes 16-bit PNGs and sequence.json");
  sub->add_option("files", o->files, "image files in order, or one folder")->required();
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--markers", o->markers,
                  "marker JSON: {\"markers\": {NAME: [u,v] | [[u,v],...]}}");
  sub->add_option("--crop", o->crop, "X,Y,W,H pixels")
      ->delimiter(',')
      ->expected(4)
      ->check(integerIn(0, 1 << 20));
  sub->add_option("--median", o->median, "median denoise radius (1 = 3x3)")
      ->check(integerIn(0, 64));
  sub->add_option("--align", o->align, "translation or similarity (needs --markers)")
      ->check(CLI::IsMember({"translation", "similarity"}));
  sub->add_option("--reference", o->reference, "frame the others are aligned to")
      ->check(integerIn(0, 100000));
  sub->add_option("--pairs", o->pairs, "stereo pairs N frames apart")->check(integerIn(0, 100000));
  sub->add_option("--angles", o->angles,
                  "FROM:STEP gantry angles of the frames (FROM in [-180, 180], STEP in "
                  "[-360, 360] degrees)");
  sub->add_flag("--ping-pong", o->pingPong, "animation runs forward then back");
  sub->callback([o, &selected] { selected = [o] { return runPrepare(*o); }; });
}

}  // namespace

void registerXrayDrr(CLI::App& xray, Action& selected);  // cmd_xray_drr.cpp

void registerXray(Registry& r) {
  CLI::App* xray = r.app.add_subcommand("xray", "LODOX geometry and radiograph tools");
  xray->require_subcommand(1);
  registerProject(*xray, r.selected);
  registerTriangulate(*xray, r.selected);
  registerPlan(*xray, r.selected);
  registerPrepare(*xray, r.selected);
  registerXrayDrr(*xray, r.selected);
}

}  // namespace dc::study::cli
