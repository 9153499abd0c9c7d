#include "study/data/protocol_two_volume.h"

#include <filesystem>

namespace dc::study {
using nlohmann::json;

namespace {
constexpr const char* kTumour = "phantom:tumour";

bool given(const json& t, const char* key) {
  return t.is_object() && t.contains(key);
}

// Keys given to a technique that does not use them.
void refuseUnused(JsonChecker& c, const json& t, const std::string& tp, std::string_view name,
                  std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (given(t, k))
      c.error(childPointer(tp, k),
              std::string("technique ") + std::string(name) + " does not use \"" + k + "\"");
}
}  // namespace

void readTwoVolumeTechnique(JsonChecker& c, const json& t, const std::string& tp,
                            TechniqueSetting& s) {
  const std::string_view name = toName(kVolumeTechniqueNames, s.name);
  if (s.name != VolumeTechnique::kDual && s.name != VolumeTechnique::kVisibility) {
    for (const char* k : kTwoVolumeTechniqueKeys)
      if (given(t, k))
        c.error(childPointer(tp, k),
                std::string("\"") + k + "\" is used only with technique dual or visibility");
    return;
  }
  if (s.name == VolumeTechnique::kDual) {
    refuseUnused(c, t, tp, name,
                 {"window", "roi_radii", "visibility", "iterations", "exponent", "discard_below",
                  "bins", "partial_storage"});
    std::string focus = "second";
    c.text(t, tp, "focus", focus);
    if (focus != "second" && focus != "first")
      c.error(childPointer(tp, "focus"),
              "focus must be \"second\" (the data set's second volume) or \"first\", not \"" +
                  focus + "\"");
    s.focusIsFirst = focus == "first";
    return;
  }
  refuseUnused(c, t, tp, name,
               {"focus", "r0", "a0", "l", "h", "context_threshold", "partial_storage"});
  VisibilitySetting& v = s.visibility;
  const json* w = c.member(t, tp, "window", false);
  const json* r = c.member(t, tp, "roi_radii", false);
  if (w && r) {
    c.error(tp,
            "technique visibility takes \"window\" (on the second volume) or \"roi_radii\" "
            "(an ellipsoid at \"roi\"), not both");
  } else if (!w && !r) {
    c.error(tp,
            "technique visibility needs \"window\" [lo, hi] or [lo, hi, ramp] on the data "
            "set's second volume, or \"roi_radii\" [rx, ry, rz] (an ellipsoid at \"roi\")");
  } else if (w) {
    const std::string wp = childPointer(tp, "window");
    std::array<double, 2> two{};
    std::array<double, 3> three{};
    const double big = 1e30;
    if (w->is_array() && w->size() == 3) {
      if (c.numbers(*w, wp, three, -big, big)) {
        if (!(three[0] <= three[1]))
          c.error(wp, "window must have lo <= hi");
        else if (three[2] < 0)
          c.error(childPointer(wp, 2), "the window's ramp must be >= 0");
        else
          v.window = three;
      }
    } else if (c.numbers(*w, wp, two, -big, big)) {
      if (!(two[0] <= two[1]))
        c.error(wp, "window must have lo <= hi");
      else
        v.window = std::array<double, 3>{two[0], two[1], 0.0};
    }
  } else {
    std::array<double, 3> radii{};
    if (c.numbers(*r, childPointer(tp, "roi_radii"), radii, 1e-6, 10.0)) v.roiRadii = radii;
  }
  c.number(t, tp, "visibility", v.visibility, 0.0, 1.0);
  c.integer(t, tp, "iterations", v.iterations, 0, 10);
  c.number(t, tp, "exponent", v.exponent, 0.0, 100.0);
  c.number(t, tp, "discard_below", v.discardBelow, 0.0, 1.0);
  c.integer(t, tp, "bins", v.bins, 8, 16);
  if (v.bins != 8 && v.bins != 16) c.error(childPointer(tp, "bins"), "bins must be 8 or 16");
}

void readSecondVolume(JsonChecker& c, const json& d, const std::string& dp,
                      const std::string& baseDir, DatasetSpec& out) {
  if (!given(d, "second")) return;
  out.secondLine = c.lineOf(childPointer(dp, "second"));
  c.text(d, dp, "second", out.second, false);
  if (out.second.empty()) return;
  if (out.second.starts_with("phantom:")) {
    if (out.second != kTumour)
      c.error(childPointer(dp, "second"),
              "second must be a volume file or \"phantom:tumour\", not \"" + out.second + "\"");
    return;
  }
  namespace fs = std::filesystem;
  fs::path sp(out.second);
  if (sp.is_relative()) sp = fs::path(baseDir) / sp;
  std::error_code ec;
  if (!fs::exists(sp, ec))
    c.error(childPointer(dp, "second"), "second volume file does not exist: " + sp.string());
  out.second = sp.string();
}

void checkSecondVolume(JsonChecker& c, const SystemSpec& system, const DatasetSpec& dataset,
                       const std::string& systemPointer) {
  if (system.system != StudySystem::kVolume || !system.volume.technique.needsSecond()) return;
  if (!dataset.second.empty()) return;
  const std::string_view name = toName(kVolumeTechniqueNames, system.volume.technique.name);
  c.error(childPointer(childPointer(systemPointer, "settings"), "technique"),
          "technique " + std::string(name) + " needs data set \"" + dataset.id +
              "\" to name its \"second\" volume (" +
              (system.volume.technique.name == VolumeTechnique::kDual
                   ? "the other modality)"
                   : "the functional volume the window applies to)"));
}

json twoVolumeParams(const TechniqueSetting& s) {
  if (s.name == VolumeTechnique::kDual)
    return json{{"roi", s.roi},
                {"r0", s.r0},
                {"a0", s.a0},
                {"l", s.l},
                {"h", s.h},
                {"context_threshold", s.contextThreshold},
                {"focus", s.focusIsFirst ? "first" : "second"}};
  const VisibilitySetting& v = s.visibility;
  json j{{"visibility", v.visibility},
         {"iterations", v.iterations},
         {"exponent", v.exponent},
         {"discard_below", v.discardBelow},
         {"bins", v.bins},
         {"modulation", "once_per_sequence"}};
  if (v.window) j["window"] = *v.window;
  if (v.roiRadii) {
    j["roi"] = s.roi;
    j["roi_radii"] = *v.roiRadii;
  }
  return j;
}

}  // namespace dc::study
