#include "study/run/view_xray.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "study/run/volume_source.h"
#include "volume/base/format.h"
#include "volume/base/input_file.h"
#include "volume/volume_io.h"
#include "xray/lodox_projection.h"

namespace dc::study {
using namespace dc::volume;
using namespace dc::xray;
using namespace dc::viewer;

struct LoadedSequence {
  std::optional<ScannerGeometry> geometry;  // `xray drr --sequence` writes its own
  std::vector<Image> images;
  std::vector<double> angles;
  std::vector<std::pair<std::string, std::vector<glm::dvec2>>> markers;
};

namespace {

namespace fs = std::filesystem;

// Marker positions: within the largest image side a geometry allows, either way.
constexpr double kMaxMarkerPx = 1 << 20;

bool isSequenceIndex(const std::string& source) {
  return fs::path(source).extension() == ".json" && fs::is_regular_file(source);
}

// The index of `xray prepare` (sequence.json) or of `xray drr --sequence` (its standard output):
// {"frames": [{"file", "theta_deg"}...], "markers": {...}, "geometry": {...}}. Frame files are
// looked up beside the index first, then as written.
Result<LoadedSequence> loadSequenceIndex(const std::string& path, bool geometryGiven) {
  auto text = readTextFile(path);
  if (!text) return std::unexpected(text.error());
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return badInput(path, "not a JSON object (or a number past the double range)");
  if (!j.contains("frames") || !j["frames"].is_array() || j["frames"].empty())
    return badInput(path, "\"frames\" must be a non-empty array");
  LoadedSequence s;
  if (j.contains("geometry")) {
    auto g = geometryFromJson(j["geometry"], path);
    if (!g) return std::unexpected(g.error());
    s.geometry = *g;
  }
  if (!geometryGiven && !s.geometry)
    return badUsage(path + " names no geometry: give the images' scanner with --geometry");
  const fs::path dir = fs::path(path).parent_path();
  for (std::size_t i = 0; i < j["frames"].size(); ++i) {
    const auto& f = j["frames"][i];
    if (!f.is_object() || !f.contains("file") || !f["file"].is_string())
      return badInput(path, strf("frame %zu has no \"file\"", i));
    if (!f.contains("theta_deg") || !f["theta_deg"].is_number())
      return badInput(path, strf("frame %zu has no \"theta_deg\" (prepare it with --angles)", i));
    if (!(std::abs(f["theta_deg"].get<double>()) <= 180))
      return badInput(path, strf("frame %zu: \"theta_deg\" must be in [-180, 180]", i));
    const fs::path file = f["file"].get<std::string>();
    const fs::path beside = dir / file.filename();
    auto image = readImage(fs::is_regular_file(beside) ? beside.string() : file.string());
    if (!image) return std::unexpected(image.error());
    s.images.push_back(std::move(*image));
    s.angles.push_back(f["theta_deg"].get<double>());
  }
  if (j.contains("markers")) {
    if (!j["markers"].is_object()) return badInput(path, "\"markers\" must be an object");
    for (const auto& [name, per] : j["markers"].items()) {
      if (!per.is_array() || per.size() != s.images.size())
        return badInput(path, "marker \"" + name + "\" needs one [u, v] per frame");
      std::vector<glm::dvec2> uv;
      for (const auto& p : per) {
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() ||
            !(std::abs(p[0].get<double>()) <= kMaxMarkerPx) ||
            !(std::abs(p[1].get<double>()) <= kMaxMarkerPx))
          return badInput(path, "marker \"" + name + "\" positions must be [u, v] in ±2^20 px");
        uv.emplace_back(p[0].get<double>(), p[1].get<double>());
      }
      s.markers.emplace_back(name, std::move(uv));
    }
  }
  return s;
}

Result<XrayView> fromSequence(const XrayViewRequest& r, XraySourceCache& cache) {
  if (r.planBudget)
    return badUsage(
        "--stereo-angle auto plans the radiographs of a volume; a sequence's angles "
        "are those it was taken at (choose the pair with --frames-apart)");
  if (!cache.sequence) {
    auto loaded = loadSequenceIndex(r.source, !r.geometry.empty());
    if (!loaded) return std::unexpected(loaded.error());
    cache.sequence = std::make_shared<const LoadedSequence>(std::move(*loaded));
  }
  const LoadedSequence* seq = cache.sequence.get();
  auto g = r.geometry.empty() ? Result<ScannerGeometry>(*seq->geometry) : loadGeometry(r.geometry);
  if (!g) return std::unexpected(g.error());
  XrayView v;
  // The sequence's markers, triangulated from all its frames through the LODOX model.
  for (const auto& [name, uv] : seq->markers) {
    std::vector<View> views;
    for (std::size_t f = 0; f < uv.size(); ++f) views.push_back({seq->angles[f], uv[f]});
    auto t = triangulate(*g, views);
    if (!t) {
      v.log.push_back("marker " + name + " not triangulated: " + t.error().message);
      continue;
    }
    v.markers.push_back(t->pointMm);
    v.log.push_back(strf("marker %s at (%.2f, %.2f, %.2f) mm, residual %.3f px, condition %.3g",
                         name.c_str(), t->pointMm.x, t->pointMm.y, t->pointMm.z, t->residualPx,
                         t->conditionNumber));
  }
  std::vector<Image> images;
  std::vector<double> angles;
  const std::size_t n = seq->images.size();
  if (r.scene.cue == Cue::kStereo && n > 2) {
    // A pair from a longer sequence: its first frame and the one framesApart later.
    if (r.framesApart < 1 || r.framesApart >= static_cast<int>(n))
      return badUsage(strf("--frames-apart must be in 1..%zu", n - 1));
    images = {seq->images[0], seq->images[r.framesApart]};
    angles = {seq->angles[0], seq->angles[r.framesApart]};
  } else {
    images = seq->images;
    angles = seq->angles;
  }
  auto scene = XrayScene::fromImages(std::move(images), angles, *g, r.scene, r.framesApart);
  if (!scene) return std::unexpected(scene.error());
  v.scene = std::move(*scene);
  v.cursorStart = g->centreOfRotationMm();  // world is the scanner frame here
  return v;
}

}  // namespace

Result<XrayView> makeXrayView(const XrayViewRequest& r, XraySourceCache& cache) {
  if (cache.sequence || isSequenceIndex(r.source)) return fromSequence(r, cache);
  if (!cache.volume) {
    auto loaded = cli::openSource(r.source, r.sourceGeometry);
    if (!loaded) return std::unexpected(loaded.error());
    if (auto ok = requireFiniteVoxel(*loaded, r.source); !ok) return std::unexpected(ok.error());
    cache.volume = std::make_shared<const Volume>(std::move(*loaded));
  }
  const Volume* vol = cache.volume.get();
  auto g = r.geometry.empty() ? fitGeometryToVolume(*vol, ScannerGeometry::statscan(), r.widthPx)
                              : loadGeometry(r.geometry);
  if (!g) return std::unexpected(g.error());
  XrayView v;
  XraySceneParams params = r.scene;
  if (r.planBudget && needsSecondEye(params.cue)) {
    auto plan = planPairForVolume(*vol, *g, params.drr, params.thetaLeftDeg, *r.planBudget);
    if (!plan) return std::unexpected(plan.error());
    params.thetaRightDeg = plan->secondThetaDeg;
    v.log.push_back("pair planned: " + plan->summary());
    v.plan = *plan;
  }
  auto scene = XrayScene::fromVolume(*vol, *g, params);
  if (!scene) return std::unexpected(scene.error());
  v.scene = std::move(*scene);
  const auto b = vol->worldBounds();
  v.cursorStart = (b[0] + b[1]) * 0.5;
  return v;
}

}  // namespace dc::study
