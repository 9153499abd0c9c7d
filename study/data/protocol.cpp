#include "study/data/protocol.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>

#include "study/data/export_labels.h"
#include "study/data/json_lines.h"
#include "study/data/markups.h"
#include "study/data/protocol_checker.h"
#include "study/data/protocol_two_volume.h"
#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::study {
namespace {

using nlohmann::json;
constexpr double kBig = std::numeric_limits<double>::max();

// [width, height] in [lo, hi], whole numbers (a fraction of a pixel is a mistake, not rounded).
bool wholePixels(JsonChecker& c, const json& j, const std::string& p, std::array<double, 2>& px,
                 double lo, double hi) {
  if (!c.numbers(j, p, px, lo, hi)) return false;
  if (std::floor(px[0]) == px[0] && std::floor(px[1]) == px[1]) return true;
  c.error(p, JsonChecker::name(p) + " must be whole numbers of pixels");
  return false;
}

void readDisplay(JsonChecker& c, const json& j, const std::string& p, DisplayProfile& d) {
  if (!c.object(j, p,
                {"screen_width_mm", "screen_height_mm", "viewing_distance_mm", "resolution",
                 "refresh_hz", "parallax_budget_deg", "stereo_output", "monitor", "window"}))
    return;
  c.number(j, p, "screen_width_mm", d.screenWidthMm, 1.0, 1e5);
  c.number(j, p, "screen_height_mm", d.screenHeightMm, 1.0, 1e5);
  c.number(j, p, "viewing_distance_mm", d.viewingDistanceMm, 1.0, 1e5);
  c.number(j, p, "refresh_hz", d.refreshHz, 1.0, 1000.0);
  c.number(j, p, "parallax_budget_deg", d.parallaxBudgetDeg, 0.01, 10.0);
  c.choice(j, p, "stereo_output", d.stereoOutput, kStereoOutputNames);
  if (const json* r = c.member(j, p, "resolution", false)) {
    std::array<double, 2> px{};
    if (wholePixels(c, *r, childPointer(p, "resolution"), px, 1, 16384)) {
      d.resolutionPx = {static_cast<int>(px[0]), static_cast<int>(px[1])};
    }
  }
  c.integer(j, p, "monitor", d.monitor, 0, 63);
  if (const json* w = c.member(j, p, "window", false)) {
    std::array<double, 2> px{};
    if (w->is_string()) {
      if (*w != "fullscreen")
        c.error(childPointer(p, "window"), "window must be \"fullscreen\" or [width, height]");
    } else if (wholePixels(c, *w, childPointer(p, "window"), px, 64, 16384)) {
      d.windowPx = std::array<int, 2>{static_cast<int>(px[0]), static_cast<int>(px[1])};
    }
  }
}

// The form of xray/drr.h's parseAttenuation (the data layer cannot include it).
bool validAttenuation(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind != "auto" && kind != "hu" && kind != "linear") return false;
  if (colon == std::string::npos) return true;
  const std::string num = spec.substr(colon + 1);
  char* end = nullptr;
  const double v = std::strtod(num.c_str(), &end);
  return !num.empty() && *end == '\0' && std::isfinite(v) && v > 0 && v <= 1e3;
}

void readXray(JsonChecker& c, const json& j, const std::string& p, XraySettings& x) {
  if (!c.object(j, p,
                {"stereo_angle_deg", "motion_range_deg", "motion_frames", "window", "attenuation"}))
    return;
  if (j.is_object() && j.contains("stereo_angle_deg") && j["stereo_angle_deg"] == "auto")
    x.stereoAngleAuto = true;  // planned per trial from the display's parallax budget
  else
    c.number(j, p, "stereo_angle_deg", x.stereoAngleDeg, 0.1, 45.0);
  c.number(j, p, "motion_range_deg", x.motionRangeDeg, 0.0, 180.0);
  c.integer(j, p, "motion_frames", x.motionFrames, 2, 720);
  if (const json* w = c.member(j, p, "window", false)) {
    std::array<double, 2> win{};
    const std::string wp = childPointer(p, "window");
    if (c.numbers(*w, wp, win, -kBig, kBig)) {
      if (!(win[0] < win[1]))
        c.error(wp, JsonChecker::name(wp) + " must have low < high");
      else
        x.window = win;
    }
  }
  c.text(j, p, "attenuation", x.attenuation);
  if (!validAttenuation(x.attenuation))
    c.error(childPointer(p, "attenuation"),
            "attenuation must be auto, hu or linear, optionally with \":COEFFICIENT\" (a "
            "positive number up to 1000), not \"" +
                x.attenuation + "\"");
}

// Seed 001's probe keys, with the ranges of `depthcue render --technique probe`.
void readProbe(JsonChecker& c, const json& t, const std::string& tp, ProbeSetting& s) {
  if (const json* r = c.member(t, tp, "probe_centre", false))
    c.numbers(*r, childPointer(tp, "probe_centre"), s.centre, -10.0, 10.0);
  if (const json* r = c.member(t, tp, "probe_size", false)) {
    if (r->is_number()) {
      double one = s.size[0];
      c.number(t, tp, "probe_size", one, 1e-6, 100.0);
      s.size = {one, one, one};
    } else {
      c.numbers(*r, childPointer(tp, "probe_size"), s.size, 1e-6, 100.0);
    }
  }
  if (const json* r = c.member(t, tp, "probe_rotation", false))
    c.numbers(*r, childPointer(tp, "probe_rotation"), s.rotationDeg, -360.0, 360.0);
  c.number(t, tp, "p", s.p, 1.0, 1000.0);
  c.number(t, tp, "q", s.q, 1.0, 1000.0);
  c.number(t, tp, "rho", s.rho, 0.0, 1.0);
  c.number(t, tp, "beta", s.beta, -100.0, 100.0);
}

void readVolume(JsonChecker& c, const json& j, const std::string& p, VolumeSettings& v) {
  if (!c.object(j, p,
                {"compositing", "transfer_function", "stereo_camera", "motion_amplitude_deg",
                 "motion_period_s", "image_size", "technique", "renderer"}))
    return;
  if (const json* t = c.member(j, p, "technique", false)) {
    const std::string tp = childPointer(p, "technique");
    TechniqueSetting& s = v.technique;
    if (c.object(*t, tp,
                 {"name",
                  "roi",
                  "r0",
                  "a0",
                  "l",
                  "h",
                  "context_threshold",
                  "partial_storage",
                  "probe_centre",
                  "probe_size",
                  "probe_rotation",
                  "p",
                  "q",
                  "rho",
                  "beta",
                  "focus",
                  "window",
                  "roi_radii",
                  "visibility",
                  "iterations",
                  "exponent",
                  "discard_below",
                  "bins"})) {
      c.choice(*t, tp, "name", s.name, kVolumeTechniqueNames, true);
      if (const json* r = c.member(*t, tp, "roi", false))
        c.numbers(*r, childPointer(tp, "roi"), s.roi, -10.0, 10.0);
      c.number(*t, tp, "r0", s.r0, 0.0, 100.0);
      c.number(*t, tp, "a0", s.a0, 0.0, 100.0);
      c.number(*t, tp, "l", s.l, 0.0, 1.0);
      c.number(*t, tp, "h", s.h, 0.0, 1.0);
      if (s.l > s.h) c.error(childPointer(tp, "l"), "technique l must not exceed h");
      c.number(*t, tp, "context_threshold", s.contextThreshold, 0.0, 1.0);
      c.integer(*t, tp, "partial_storage", s.partialStorage, 1, 1000000);
      readProbe(c, *t, tp, s.probe);
      readTwoVolumeTechnique(c, *t, tp, s);
    }
  }
  c.choice(j, p, "compositing", v.compositing, kCompositingNames);
  c.choice(j, p, "renderer", v.renderer, kVolumeRendererSettingNames);
  if (v.renderer == VolumeRendererSetting::kStack && v.technique.name != VolumeTechnique::kPlain)
    c.error(childPointer(p, "renderer"),
            "renderer \"stack\" draws no focus+context technique (technique \"" +
                std::string(toName(kVolumeTechniqueNames, v.technique.name)) +
                "\"): use \"raycast\" or \"auto\"");
  std::string tf;
  c.text(j, p, "transfer_function", tf);
  if (!tf.empty()) {
    v.transferFunction.tissue = parseName(kTissuePresetNames, tf);
    v.transferFunction.nameOrPath = v.transferFunction.tissue ? "" : tf;
  }
  v.transferFunctionLine = c.lineOf(childPointer(p, "transfer_function"));
  c.choice(j, p, "stereo_camera", v.stereoCamera, kStereoCameraNames);
  c.number(j, p, "motion_amplitude_deg", v.motionAmplitudeDeg, 0.0, 90.0);
  c.number(j, p, "motion_period_s", v.motionPeriodS, 0.1, 600.0);
  c.integer(j, p, "image_size", v.imageSize, 16, 8192);
}

void readSystems(JsonChecker& c, const json& j, Protocol& pr) {
  const std::string p = "/systems";
  if (!j.is_array() || j.empty()) {
    c.error(p, "systems must be a non-empty array of {\"system\", \"dataset\", \"settings\"}");
    return;
  }
  std::set<StudySystem> seen;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string sp = childPointer(p, i);
    if (!c.object(j[i], sp, {"system", "dataset", "settings"})) continue;
    SystemSpec s;
    const bool known = c.choice(j[i], sp, "system", s.system, kStudySystemNames, true);
    if (known && !seen.insert(s.system).second)
      c.error(sp, "system \"" + std::string(toString(s.system)) + "\" is listed twice");
    c.text(j[i], sp, "dataset", s.dataset, true);
    if (const json* st = c.member(j[i], sp, "settings", false); st && known) {
      if (s.system == StudySystem::kXray)
        readXray(c, *st, childPointer(sp, "settings"), s.xray);
      else
        readVolume(c, *st, childPointer(sp, "settings"), s.volume);
    }
    pr.systems.push_back(std::move(s));
  }
}

void readCues(JsonChecker& c, const json& j, Protocol& pr) {
  const std::string p = "/cues";
  if (!j.is_array() || j.empty()) {
    c.error(p, "cues must be a non-empty array of \"" + nameList(kCueNames, "\", \"") + "\"");
    return;
  }
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string cp = childPointer(p, i);
    auto cue = j[i].is_string() ? parseCue(j[i].get<std::string>()) : std::nullopt;
    if (!cue) {
      c.error(cp, JsonChecker::name(cp) + " = " + j[i].dump() +
                      " is not one of: " + nameList(kCueNames));
    } else if (std::find(pr.cues.begin(), pr.cues.end(), *cue) != pr.cues.end()) {
      c.error(cp, "cue \"" + j[i].get<std::string>() + "\" is listed twice");
    } else {
      pr.cues.push_back(*cue);
    }
  }
}

void readFeatures(JsonChecker& c, const json& j, const std::string& p, DatasetSpec& d,
                  const std::optional<std::array<double, 3>>& dims) {
  if (j.is_string()) {
    if (j.get<std::string>() != "phantom") {
      c.error(p, JsonChecker::name(p) + " must be \"phantom\" or an array of feature points");
    } else if (!d.isPhantom()) {
      c.error(p, "features \"phantom\" needs a phantom source, not \"" + d.source + "\"");
    } else {
      d.phantomFeatures = true;
    }
    return;
  }
  if (!j.is_array() || j.empty()) {
    c.error(p, JsonChecker::name(p) + " must be \"phantom\" or a non-empty array");
    return;
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string fp = childPointer(p, i);
    if (!c.object(j[i], fp, {"id", "name", "instruction", "unit", "voxel"})) continue;
    FeaturePoint f;
    c.text(j[i], fp, "id", f.id, true);
    c.text(j[i], fp, "name", f.name);
    c.text(j[i], fp, "instruction", f.instruction);
    if (f.name.empty()) f.name = f.id;
    if (!f.id.empty() && !ids.insert(f.id).second) c.error(fp, "feature \"" + f.id + "\" twice");
    const json* unit = c.member(j[i], fp, "unit", false);
    const json* voxel = c.member(j[i], fp, "voxel", false);
    if ((unit != nullptr) == (voxel != nullptr)) {
      c.error(fp, JsonChecker::name(fp) + " needs exactly one of \"unit\" or \"voxel\"");
      continue;
    }
    f.line = c.lineOf(fp);
    if (unit) {
      c.numbers(*unit, childPointer(fp, "unit"), f.unit, 0.0, 1.0);
    } else {
      std::array<double, 3> v{};
      if (c.numbers(*voxel, childPointer(fp, "voxel"), v, -0.5, kBig)) {
        f.voxel = v;
        f.line = c.lineOf(childPointer(fp, "voxel"));
        // Without "dims" the file's are used once it is read (study run and study check).
        f.unitKnown = dims.has_value();
        if (dims) {
          // The cell box [−½, n−½] maps to [0, 1], as Volume::unitFromVoxel does.
          for (int a = 0; a < 3; ++a) f.unit[a] = (v[a] + 0.5) / (*dims)[a];
          for (int a = 0; a < 3; ++a) {
            if (f.unit[a] > 1.0) c.error(childPointer(fp, "voxel"), "voxel lies outside dims");
          }
        }
      }
    }
    d.features.push_back(f);
  }
}

// "markups": a 3D Slicer markups file; its points become the features, in RAS until the volume
// is read (study/run places them through the volume's world transform).
void readMarkupsFeatures(JsonChecker& c, const json& j, const std::string& p,
                         const std::string& baseDir, DatasetSpec& d) {
  if (!j.is_string() || j.get<std::string>().empty()) {
    c.error(p, JsonChecker::name(p) + " must be the path of a .mrk.json or .fcsv file");
    return;
  }
  std::filesystem::path mp(j.get<std::string>());
  if (mp.is_relative()) mp = std::filesystem::path(baseDir) / mp;
  d.markups = mp.string();
  auto points = loadMarkups(d.markups);
  if (!points) {
    c.error(p, "markups: " + points.error().str());
    return;
  }
  for (const MarkupPoint& m : *points) {
    FeaturePoint f;
    f.id = m.label;
    f.name = m.label;
    f.instruction = m.description.empty() ? m.label : m.description;
    f.rasMm = m.rasMm;
    f.unitKnown = false;
    f.line = c.lineOf(p);
    f.markupsFile = d.markups;
    f.markupsLine = m.line;
    d.features.push_back(std::move(f));
  }
}

// Three letters, one of each pair R/L, A/P, S/I (volume/patient_frame.h parses them).
bool isVoxelOrientation(const std::string& code) {
  if (code.size() != 3) return false;
  int seen = 0;
  for (char ch : code) {
    const auto at = std::string_view("RLAPSI").find(ch);
    if (at == std::string_view::npos || (seen & (1 << (at / 2)))) return false;
    seen |= 1 << (at / 2);
  }
  return true;
}

void readDatasets(JsonChecker& c, const json& j, const std::string& baseDir, Protocol& pr) {
  const std::string p = "/datasets";
  if (!j.is_array() || j.empty()) {
    c.error(p, "datasets must be a non-empty array of {\"id\", \"source\", \"features\"}");
    return;
  }
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string dp = childPointer(p, i);
    if (!c.object(j[i], dp,
                  {"id", "source", "features", "markups", "dims", "spacing", "orientation", "view",
                   "second"}))
      continue;
    DatasetSpec d;
    d.line = c.lineOf(dp);
    d.sourceLine = c.lineOf(childPointer(dp, "source"));
    c.text(j[i], dp, "id", d.id, true);
    if (!d.id.empty() && pr.dataset(d.id)) c.error(dp, "data set \"" + d.id + "\" twice");
    c.text(j[i], dp, "source", d.source, true);
    if (!d.source.empty() && !d.isPhantom()) {
      namespace fs = std::filesystem;
      fs::path sp(d.source);
      if (sp.is_relative()) sp = fs::path(baseDir) / sp;
      std::error_code ec;
      if (!fs::exists(sp, ec)) {
        c.error(childPointer(dp, "source"), "data set file does not exist: " + sp.string());
      }
      d.source = sp.string();
    }
    std::optional<std::array<double, 3>> dims;
    if (const json* dj = c.member(j[i], dp, "dims", false)) {
      std::array<double, 3> v{};
      if (c.numbers(*dj, childPointer(dp, "dims"), v, 1.0, 1e6)) dims = v;
      d.dims = dims;
      d.dimsLine = c.lineOf(childPointer(dp, "dims"));
    }
    if (const json* sj = c.member(j[i], dp, "spacing", false)) {
      // The readers' voxel-size range (volume/volume_geometry.h kMinSpacing, kMaxSpacing).
      std::array<double, 3> v{};
      if (c.numbers(*sj, childPointer(dp, "spacing"), v, 1e-6, 1e6)) d.spacingMm = v;
    }
    c.text(j[i], dp, "orientation", d.orientation, false);
    if (!d.orientation.empty() && !isVoxelOrientation(d.orientation)) {
      c.error(childPointer(dp, "orientation"),
              "orientation must be three letters, one of R/L, A/P and S/I each (e.g. LPS), not \"" +
                  d.orientation + "\"");
    }
    c.choice(j[i], dp, "view", d.view, kDatasetViewNames);
    readSecondVolume(c, j[i], dp, baseDir, d);
    const json* markups = c.member(j[i], dp, "markups", false);
    if (const json* f = c.member(j[i], dp, "features", !markups); f && markups) {
      c.error(dp, JsonChecker::name(dp) + " needs \"features\" or \"markups\", not both");
    } else if (f) {
      readFeatures(c, *f, childPointer(dp, "features"), d, dims);
    } else if (markups) {
      readMarkupsFeatures(c, *markups, childPointer(dp, "markups"), baseDir, d);
    }
    pr.datasets.push_back(std::move(d));
  }
}

void readTrials(JsonChecker& c, const json& j, TrialSettings& t) {
  const std::string p = "/trials";
  if (!c.object(j, p,
                {"per_condition", "practice_per_condition", "time_limit_s", "cursor_start",
                 "target_cue"}))
    return;
  c.choice(j, p, "target_cue", t.targetCue, kTargetCueNames);
  c.integer(j, p, "per_condition", t.perCondition, 1, 1000, true);
  c.integer(j, p, "practice_per_condition", t.practicePerCondition, 0, 100);
  c.number(j, p, "time_limit_s", t.timeLimitS, 1.0, 86400.0);
  if (const json* s = c.member(j, p, "cursor_start", false)) {
    c.numbers(*s, childPointer(p, "cursor_start"), t.cursorStart, 0.0, 1.0);
  }
}

void readCounterbalancing(JsonChecker& c, const json& j, Counterbalancing& cb) {
  const std::string p = "/counterbalancing";
  if (!c.object(j, p, {"cue_order", "system_order", "shuffle_features", "seed"})) return;
  c.choice(j, p, "cue_order", cb.cueOrder, kCueOrderNames);
  c.choice(j, p, "system_order", cb.systemOrder, kSystemOrderNames);
  c.boolean(j, p, "shuffle_features", cb.shuffleFeatures);
  if (const json* s = c.member(j, p, "seed", false)) {
    if (!s->is_number_unsigned())
      c.error(childPointer(p, "seed"), "seed must be an integer ≥ 0");
    else
      cb.seed = s->get<std::uint64_t>();
  }
}

// Checks that need the whole document: references between sections.
void crossCheck(JsonChecker& c, const Protocol& pr) {
  if (pr.trials.targetCue == TargetCue::kHighlight) {
    // Highlighting draws the feature itself distinct, so it must know the feature's extent.
    for (std::size_t i = 0; i < pr.datasets.size(); ++i) {
      if (pr.datasets[i].phantomFeatures) continue;
      c.error(childPointer(childPointer("/datasets", i), "features"),
              "target_cue \"highlight\" needs features with a known extent (\"features\": "
              "\"phantom\"); data set \"" +
                  pr.datasets[i].id + "\" lists points: use target_cue \"text\"");
    }
  }
  for (std::size_t i = 0; i < pr.systems.size(); ++i) {
    const auto& s = pr.systems[i];
    if (!s.dataset.empty() && !pr.datasets.empty() && !pr.dataset(s.dataset)) {
      c.error(childPointer(childPointer("/systems", i), "dataset"),
              "system " + std::string(toString(s.system)) + " names data set \"" + s.dataset +
                  "\", which is not in datasets");
    } else if (const DatasetSpec* d = pr.dataset(s.dataset)) {
      checkSecondVolume(c, s, *d, childPointer("/systems", i));
    }
  }
}

}  // namespace

const DatasetSpec* Protocol::dataset(std::string_view id) const {
  for (const auto& d : datasets) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

std::expected<Protocol, ProtocolErrors> parseProtocol(std::string_view text,
                                                      const std::string& file,
                                                      const std::string& baseDir) {
  auto parsed = parseJsonWithLines(text, file);
  if (!parsed) return std::unexpected(ProtocolErrors{parsed.error()});
  const json& j = parsed->value;
  JsonChecker c(parsed->lines, file);
  Protocol pr;
  pr.file = file;
  pr.text = std::string(text);
  pr.digest = textDigest(text);
  pr.hash = protocolHash(text);
  if (!c.object(j, "",
                {"format", "version", "name", "description", "systems", "cues", "datasets",
                 "trials", "display", "counterbalancing", "feedback_prompt", "export"}))
    return std::unexpected(c.takeErrors());
  std::string format;
  c.choice(j, "", "format", format, {"depthcue-protocol"}, true);
  int version = 1;
  c.integer(j, "", "version", version, 1, 1, true);
  c.text(j, "", "name", pr.name, true);
  c.text(j, "", "description", pr.description);
  c.text(j, "", "feedback_prompt", pr.feedbackPrompt);
  if (const json* e = c.member(j, "", "export", false)) readExportLabels(c, *e, pr.exportLabels);
  if (const json* s = c.member(j, "", "datasets", true)) readDatasets(c, *s, baseDir, pr);
  if (const json* s = c.member(j, "", "systems", true)) readSystems(c, *s, pr);
  if (const json* s = c.member(j, "", "cues", true)) readCues(c, *s, pr);
  if (const json* s = c.member(j, "", "trials", true)) readTrials(c, *s, pr.trials);
  if (const json* s = c.member(j, "", "display", false)) readDisplay(c, *s, "/display", pr.display);
  if (const json* s = c.member(j, "", "counterbalancing", false))
    readCounterbalancing(c, *s, pr.counterbalancing);
  crossCheck(c, pr);
  if (!c.ok()) return std::unexpected(c.takeErrors());
  return pr;
}

std::expected<Protocol, ProtocolErrors> loadProtocol(const std::string& path) {
  namespace fs = std::filesystem;
  auto text = readTextFile(path);
  if (!text) return std::unexpected(ProtocolErrors{text.error()});
  const std::string base = fs::path(path).parent_path().string();
  return parseProtocol(*text, path, base.empty() ? "." : base);
}

std::string TechniqueSetting::paramsJson() const {
  if (name == VolumeTechnique::kPlain) return "";
  if (name == VolumeTechnique::kDual || name == VolumeTechnique::kVisibility)
    return twoVolumeParams(*this).dump();
  if (name == VolumeTechnique::kProbe)
    return json{{"probe_centre", probe.centre},
                {"probe_size", probe.size},
                {"probe_rotation", probe.rotationDeg},
                {"p", probe.p},
                {"q", probe.q},
                {"rho", probe.rho},
                {"beta", probe.beta}}
        .dump();
  return json{{"roi", roi},
              {"r0", r0},
              {"a0", a0},
              {"l", l},
              {"h", h},
              {"context_threshold", contextThreshold},
              {"partial_storage", partialStorage}}
      .dump();
}

std::string textDigest(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return strf("%016llx", static_cast<unsigned long long>(h));
}

DisplayProfile storedDisplay(std::string_view protocolText) {
  DisplayProfile d;
  const json j = json::parse(protocolText, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("display") || !j["display"].is_object()) return d;
  const json& v = j["display"];
  for (auto [key, out] : {std::pair{"screen_width_mm", &d.screenWidthMm},
                          std::pair{"viewing_distance_mm", &d.viewingDistanceMm},
                          std::pair{"parallax_budget_deg", &d.parallaxBudgetDeg}})
    if (v.contains(key) && v[key].is_number()) *out = v[key].get<double>();
  if (v.contains("stereo_output") && v["stereo_output"].is_string()) {
    if (auto o = parseName(kStereoOutputNames, v["stereo_output"].get<std::string>()))
      d.stereoOutput = *o;
  }
  return d;
}

std::string protocolHash(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return textDigest(text);
  return textDigest(j.dump());
}

}  // namespace dc::study
