// depthcue xray project|triangulate|plan|drr and depthcue bench drr: the LODOX tools.

#include <algorithm>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/run/commands.h"
#include "volume/strings.h"
#include "volume/volume_io.h"
#include "xray/drr.h"
#include "xray/lodox_projection.h"
#include "xray/stereo_plan.h"

namespace dc::cli {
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
  sub->add_option("--theta", o->theta, "gantry angle in degrees")->required();
  sub->add_option("--point", o->point, "X,Y,Z in the scanner frame")
      ->delimiter(',')
      ->expected(3)
      ->required();
  sub->add_option("--units", o->units, "units of --point: mm or px")
      ->check(CLI::IsMember({"mm", "px"}));
  sub->callback([o, &selected] {
    selected = [o] {
      auto g = geometryOrDefault(o->geometry);
      if (!g) return report(g.error());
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
Result<BoundingRegion> volumeRegion(const std::string& source, const ScannerGeometry& g) {
  auto v = openVolume(source);
  if (!v) return std::unexpected(v.error());
  const auto [lo, hi] = v->worldBounds();
  const glm::dvec3 shift(scannerFromWorld(*v, g, DrrOptions{})[3]);
  return BoundingRegion{lo + shift, hi + shift};
}

void registerPlan(CLI::App& xray, Action& selected) {
  struct Opts {
    std::string geometry, volume, direction = "auto";
    double theta = 0;
    std::vector<double> region;
    std::optional<double> parallaxPx, parallaxDeg;
    ParallaxBudget budget;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = xray.add_subcommand(
      "plan", "the second scan angle whose largest parallax over a region meets a budget");
  sub->add_option("--geometry", o->geometry, "scanner geometry JSON (default: Statscan-like)");
  sub->add_option("--theta", o->theta, "first gantry angle in degrees")->required();
  auto* region = sub->add_option("--region", o->region, "X0,Y0,Z0,X1,Y1,Z1 scanner mm box")
                     ->delimiter(',')
                     ->expected(6);
  sub->add_option("--volume", o->volume,
                  "or: the box of a volume centred on the centre of "
                  "rotation (file or phantom:head[:N])")
      ->excludes(region);
  auto* px = sub->add_option("--parallax-px", o->parallaxPx, "budget in radiograph pixels");
  sub->add_option("--parallax-deg", o->parallaxDeg, "budget as visual angle (default 1.5)")
      ->excludes(px);
  sub->add_option("--viewing-distance-mm", o->budget.viewingDistanceMm, "eye to screen");
  sub->add_option("--screen-pixel-mm", o->budget.screenPixelMm, "size of a screen pixel");
  sub->add_option("--display-scale", o->budget.screenPxPerImagePx,
                  "screen pixels per radiograph pixel");
  sub->add_option("--direction", o->direction, "+, - or auto")
      ->check(CLI::IsMember({"+", "-", "auto"}));
  sub->callback([o, &selected] {
    selected = [o] {
      auto g = geometryOrDefault(o->geometry);
      if (!g) return report(g.error());
      Result<BoundingRegion> box = badUsage("xray plan needs --region or --volume");
      if (o->region.size() == 6) {
        box = BoundingRegion{{o->region[0], o->region[1], o->region[2]},
                             {o->region[3], o->region[4], o->region[5]}};
      } else if (!o->volume.empty()) {
        box = volumeRegion(o->volume, *g);
      }
      if (!box) return report(box.error());
      ParallaxBudget b = o->budget;
      if (o->parallaxPx) {
        b.kind = ParallaxBudget::Kind::kImagePx;
        b.value = *o->parallaxPx;
      } else if (o->parallaxDeg) {
        b.value = *o->parallaxDeg;
      }
      const int dir = o->direction == "+" ? 1 : o->direction == "-" ? -1 : 0;
      auto plan = planStereoPair(*g, o->theta, *box, b, dir);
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
    };
  });
}

}  // namespace

void registerXrayDrr(CLI::App& xray, Registry& r);  // cmd_xray_drr.cpp: drr, bench drr

void registerXray(Registry& r) {
  CLI::App* xray = r.app.add_subcommand("xray", "LODOX geometry and radiograph tools");
  xray->require_subcommand(1);
  registerProject(*xray, r.selected);
  registerTriangulate(*xray, r.selected);
  registerPlan(*xray, r.selected);
  registerXrayDrr(*xray, r);
}

}  // namespace dc::cli
