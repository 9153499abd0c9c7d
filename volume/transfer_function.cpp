#include "volume/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::volume {
namespace {

template <class P, class Get>
auto interpolate(const std::vector<P>& pts, double v, Get get) {
  using R = decltype(get(pts.front()));
  if (pts.empty()) return R{};
  if (v <= pts.front().value) return get(pts.front());
  if (v >= pts.back().value) return get(pts.back());
  auto it =
      std::upper_bound(pts.begin(), pts.end(), v, [](double x, const P& p) { return x < p.value; });
  const P& b = *it;
  const P& a = *(it - 1);
  const double span = b.value - a.value;
  const double t = span > 0 ? (v - a.value) / span : 1.0;
  return R(get(a) + (get(b) - get(a)) * t);
}

// A transfer function's data values: past any scanner's units, and far enough inside the
// double range that spans between points stay finite.
constexpr double kMaxValue = 1e30;
// Its reference spacing, in the range of a volume's spacings.
constexpr double kMinReferenceSpacing = 1e-6, kMaxReferenceSpacing = 1e6;
std::string presetNameList() {
  std::string s;
  for (const PresetInfo& p : presetInfos()) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

}  // namespace

double correctOpacity(double alpha, double ratio) {
  if (alpha <= 0.0) return 0.0;
  if (alpha >= 1.0) return 1.0;
  return -std::expm1(ratio * std::log1p(-alpha));
}

TransferFunction::TransferFunction(std::vector<ColourPoint> colour,
                                   std::vector<OpacityPoint> opacity, double referenceSpacing)
    : colour_(std::move(colour)),
      opacity_(std::move(opacity)),
      referenceSpacing_(referenceSpacing) {
  std::stable_sort(colour_.begin(), colour_.end(),
                   [](auto& a, auto& b) { return a.value < b.value; });
  std::stable_sort(opacity_.begin(), opacity_.end(),
                   [](auto& a, auto& b) { return a.value < b.value; });
}

glm::dvec3 TransferFunction::colour(double value) const {
  return interpolate(colour_, value, [](const ColourPoint& p) { return p.rgb; });
}

double TransferFunction::opacity(double value) const {
  return interpolate(opacity_, value, [](const OpacityPoint& p) { return p.alpha; });
}

double TransferFunction::opacity(double value, double sampleSpacing) const {
  return correctOpacity(opacity(value), sampleSpacing / referenceSpacing_);
}

double TransferFunction::firstVisibleValue() const {
  if (opacity_.empty()) return std::numeric_limits<double>::infinity();
  if (opacity_.front().alpha > 0) return -std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < opacity_.size(); ++i) {
    if (opacity_[i].alpha > 0) return opacity_[i - 1].value;
  }
  return std::numeric_limits<double>::infinity();
}

std::vector<glm::vec4> TransferFunction::bake(double lo, double hi, int n,
                                              double sampleSpacing) const {
  std::vector<glm::vec4> table(std::max(n, 1));
  const double ratio = sampleSpacing / referenceSpacing_;
  for (int i = 0; i < n; ++i) {
    double v = n > 1 ? lo + (hi - lo) * i / (n - 1) : lo;
    table[i] =
        glm::vec4(glm::vec3(colour(v)), static_cast<float>(correctOpacity(opacity(v), ratio)));
  }
  return table;
}

std::string TransferFunction::toJson() const {
  nlohmann::json j;
  j["reference_spacing"] = referenceSpacing_;
  for (const auto& p : colour_) j["colour"].push_back({p.value, p.rgb.r, p.rgb.g, p.rgb.b});
  for (const auto& p : opacity_) j["opacity"].push_back({p.value, p.alpha});
  return j.dump(2);
}

Result<TransferFunction> TransferFunction::fromJson(std::string_view text, std::string_view file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Also numbers past the double range (1e999), which the parser refuses.
    return badInput(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return badInput(file, "a transfer function must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "colour" && it.key() != "opacity" && it.key() != "reference_spacing") {
      return badInput(
          file, "unknown key \"" + it.key() + "\" (expected colour, opacity, reference_spacing)");
    }
  }
  std::vector<ColourPoint> colour;
  std::vector<OpacityPoint> opacity;
  double ds0 = 1.0;
  auto num = [](const nlohmann::json& x) { return x.is_number(); };
  if (j.contains("reference_spacing")) {
    const double ds = num(j["reference_spacing"]) ? j["reference_spacing"].get<double>() : 0;
    if (!(ds >= kMinReferenceSpacing && ds <= kMaxReferenceSpacing)) {
      return badInput(file, "reference_spacing must be a number in [1e-6, 1e6]");
    }
    ds0 = j["reference_spacing"].get<double>();
  }
  if (!j.contains("colour") || !j["colour"].is_array() || j["colour"].empty()) {
    return badInput(file, "colour must be a non-empty array of [value, r, g, b]");
  }
  if (!j.contains("opacity") || !j["opacity"].is_array() || j["opacity"].empty()) {
    return badInput(file, "opacity must be a non-empty array of [value, alpha]");
  }
  for (const auto& p : j["colour"]) {
    if (!p.is_array() || p.size() != 4 || !std::all_of(p.begin(), p.end(), num)) {
      return badInput(file, "each colour point must be [value, r, g, b] numbers");
    }
    glm::dvec3 rgb(p[1].get<double>(), p[2].get<double>(), p[3].get<double>());
    if (glm::any(glm::lessThan(rgb, glm::dvec3(0))) ||
        glm::any(glm::greaterThan(rgb, glm::dvec3(1)))) {
      return badInput(file, "colour components must lie in [0, 1]");
    }
    if (!(std::abs(p[0].get<double>()) <= kMaxValue))
      return badInput(file,
                      strf("colour point value %g is outside [-1e30, 1e30]", p[0].get<double>()));
    colour.push_back({p[0].get<double>(), rgb});
  }
  for (const auto& p : j["opacity"]) {
    if (!p.is_array() || p.size() != 2 || !std::all_of(p.begin(), p.end(), num)) {
      return badInput(file, "each opacity point must be [value, alpha] numbers");
    }
    double a = p[1].get<double>();
    if (!(a >= 0 && a <= 1)) return badInput(file, "opacity must lie in [0, 1]");
    if (!(std::abs(p[0].get<double>()) <= kMaxValue))
      return badInput(file,
                      strf("opacity point value %g is outside [-1e30, 1e30]", p[0].get<double>()));
    opacity.push_back({p[0].get<double>(), a});
  }
  return TransferFunction(std::move(colour), std::move(opacity), ds0);
}

Result<TransferFunction> TransferFunction::load(const std::string& path) {
  // Through readTextFile: a missing file, a folder, a device or a FIFO is bad input, never a
  // read that blocks.
  auto text = readTextFile(path, std::uint64_t{16} << 20);
  if (!text) return std::unexpected(text.error());
  return fromJson(*text, path);
}

const std::vector<PresetInfo>& presetInfos() {
  using enum PresetUnits;
  static const std::vector<PresetInfo> kInfos = {
      {"ct-bone", kHounsfield, "CT: bone opaque white from 150 HU, soft tissue clear"},
      {"ct-soft-tissue", kHounsfield, "CT: fat and muscle faint, bone denser (-200..1500 HU)"},
      {"ct-skin", kHounsfield, "CT: the skin surface opaque (from -600 HU)"},
      {"ct-xray", kHounsfield, "CT densities for the additive (X-ray-like) mode"},
      {"mr", kRelative, "MR/PET: the background clear, tissue grey to white by intensity"},
      {"phantom", kHounsfield, "the head phantom: skin, brain, skull and the beads in yellow"},
      {"phantom-beads", kHounsfield,
       "the head phantom for a participant: beads opaque, rest faint"},
  };
  return kInfos;
}

std::vector<std::string> TransferFunction::presetNames() {
  std::vector<std::string> names;
  for (const PresetInfo& p : presetInfos()) names.push_back(p.name);
  return names;
}

std::string TransferFunction::presetList() {
  std::string s =
      "  auto            (from the data) air/soft tissue/bone or background/tissue "
      "found in the histogram\n";
  for (const PresetInfo& p : presetInfos()) {
    const char* units = p.units == PresetUnits::kHounsfield ? "(HU)" : "(relative)";
    s += strf("  %-15s %-15s %s\n", p.name.c_str(), units, p.description.c_str());
  }
  return s;
}

TransferFunction TransferFunction::withValuesMapped(double scale, double offset) const {
  TransferFunction t = *this;
  for (ColourPoint& p : t.colour_) p.value = scale * p.value + offset;
  for (OpacityPoint& p : t.opacity_) p.value = scale * p.value + offset;
  return t;
}

Result<TransferFunction> TransferFunction::preset(std::string_view name) {
  const glm::dvec3 bone(0.95, 0.92, 0.85), flesh(0.85, 0.45, 0.35), skin(0.95, 0.75, 0.6);
  if (name == "ct-bone")
    return TransferFunction({{150, flesh}, {400, bone}, {2000, glm::dvec3(1)}},
                            {{150, 0}, {400, 0.15}, {1200, 0.6}, {3000, 0.8}});
  if (name == "ct-soft-tissue")
    return TransferFunction({{-200, skin}, {40, flesh}, {300, bone}},
                            {{-200, 0}, {-50, 0.02}, {60, 0.08}, {300, 0.3}, {1500, 0.6}});
  if (name == "ct-skin")
    return TransferFunction({{-500, skin}, {200, skin}, {1000, bone}},
                            {{-600, 0}, {-300, 0.3}, {200, 0.4}, {1000, 0.8}});
  if (name == "ct-xray")
    return TransferFunction({{-1000, glm::dvec3(1)}, {3000, glm::dvec3(1)}},
                            // Densities for the weighted additive (X-ray-like) mode, whose
                            // image is the mean opacity along each ray.
                            {{-1000, 0}, {-500, 0}, {0, 0.25}, {1000, 0.6}, {3000, 1.0}});
  if (name == "mr")  // relative: 0 the background, 1 the body's 98th percentile
    return TransferFunction(
        {{0, glm::dvec3(0.3)}, {0.5, glm::dvec3(0.8, 0.7, 0.6)}, {1.0, glm::dvec3(1)}},
        {{0, 0}, {0.3, 0}, {0.6, 0.03}, {1.0, 0.3}});
  // The head phantom's tissues: skin, brain, skull, and the beads in yellow.
  const std::vector<ColourPoint> phantom = {{-1000, glm::dvec3(0)},
                                            {0, skin},
                                            {60, flesh},
                                            {900, bone},
                                            {2400, glm::dvec3(1.0, 0.85, 0.2)}};
  if (name == "phantom")
    return TransferFunction(phantom, {{-1000, 0},
                                      {-300, 0},
                                      {0, 0.01},
                                      {60, 0.02},
                                      {600, 0.12},
                                      {1200, 0.3},
                                      {2200, 0.9},
                                      {2500, 1.0}});
  if (name == "phantom-beads")
    // The head phantom for a participant: skin and brain all but clear, the skull a faint
    // shell, the beads opaque, so that what is looked for shows through.
    return TransferFunction(phantom, {{-1000, 0},
                                      {-300, 0},
                                      {0, 0.002},
                                      {60, 0.003},
                                      {600, 0.03},
                                      {1200, 0.08},
                                      {1800, 0.3},
                                      {2200, 0.9},
                                      {2500, 1.0}});
  return badUsage("unknown transfer function preset \"" + std::string(name) + "\" (auto, " +
                  presetNameList() + "; --tf list says what each shows)");
}

}  // namespace dc::volume
