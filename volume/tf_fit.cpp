#include "volume/tf_fit.h"

#include <algorithm>
#include <cmath>

namespace dc::volume {
namespace {

// A span that is never zero, for constant or all-background data.
double span(double lo, double hi) {
  return hi > lo ? hi - lo : std::max(1e-6, std::abs(lo) * 1e-3 + 1e-6);
}

TransferFunction greyRamp(double lo, double hi, std::vector<OpacityPoint> opacity) {
  return TransferFunction({{lo, glm::dvec3(0.0)}, {hi, glm::dvec3(1.0)}}, std::move(opacity));
}

}  // namespace

Result<TransferFunction> fittedPreset(std::string_view name, const DataUnits& u) {
  auto tf = TransferFunction::preset(name);
  if (!tf) return tf;
  const auto& infos = presetInfos();
  const auto it =
      std::find_if(infos.begin(), infos.end(), [&](const PresetInfo& p) { return p.name == name; });
  if (it->units == PresetUnits::kHounsfield) {
    if (!u.isCt()) return tf;  // the values are taken as HU (the caller asked for a CT preset)
    return tf->withValuesMapped(1.0 / u.huPerValue, -u.huOffset / u.huPerValue);
  }
  return tf->withValuesMapped(span(u.background, u.bodyP98), u.background);
}

TransferFunction autoTransferFunction(const DataUnits& u, CompositeMode mode) {
  // The body threshold: the first value counted as body above the background.
  const double threshold = std::isfinite(u.backgroundHi) ? u.backgroundHi : u.bodyP02;
  // A background inside the value range (a statistic map's zeros) stays clear: the ramps
  // start above it, so only the body's values above the background show.
  const double lo = std::isfinite(u.backgroundLo) ? threshold : std::min(threshold, u.bodyP02);
  const double hi = lo + span(lo, u.bodyP98);
  switch (mode) {
    case CompositeMode::kMip:  // the brightest sample is mostly denser than p98: room above it
      return greyRamp(lo, hi + (hi - u.bodyP50), {{lo, 0.0}, {lo + 1e-3 * (hi - lo), 1.0}});
    case CompositeMode::kMinip: {  // the darkest sample inside is mostly below the median
      const double top = u.bodyP50 + 0.5 * (u.bodyP98 - u.bodyP50);
      return greyRamp(u.bodyP02, u.bodyP02 + span(u.bodyP02, top),
                      {{u.bodyP02 - span(u.bodyP02, top), 1.0}});
    }
    case CompositeMode::kAdditive:
      return TransferFunction({{lo, glm::dvec3(1.0)}, {hi, glm::dvec3(1.0)}},
                              {{lo, 0.0}, {lo + 1e-3 * (hi - lo), 0.1}, {hi, 1.0}});
    case CompositeMode::kDvr:
      break;
  }
  if (u.isCt()) {
    const glm::dvec3 bone(0.95, 0.92, 0.85), flesh(0.85, 0.45, 0.35), skin(0.95, 0.75, 0.6);
    const double tissue = u.bodyPeak;
    const double boneLo = std::max(u.fromHu(300.0), tissue + 0.1 * (tissue - u.background));
    const double boneHi = std::max(u.fromHu(1200.0), boneLo + 0.5 * (boneLo - tissue));
    const double edge = std::min(threshold, tissue);
    return TransferFunction(
        {{edge, skin}, {tissue, flesh}, {boneLo, bone}, {boneHi, glm::dvec3(1.0)}},
        {{edge, 0.0},
         {0.5 * (edge + tissue), 0.004},
         {tissue, 0.006},
         {boneLo, 0.05},
         {boneHi, 0.6}});
  }
  return TransferFunction(
      {{lo, glm::dvec3(0.25)}, {u.bodyP50, glm::dvec3(0.7)}, {hi, glm::dvec3(1.0)}},
      {{lo, 0.0}, {u.bodyP50, 0.02}, {hi, 0.2}});
}

double autoExposure(Image& image) {
  const int colours = std::min(3, image.channels);
  std::vector<float> level;
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t i = 0; i < n; ++i) {
    float m = 0.0f;
    for (int c = 0; c < colours; ++c) m = std::max(m, image.pixels[i * image.channels + c]);
    if (m > 0.0f) level.push_back(m);
  }
  if (level.empty()) return 1.0;
  const auto q = level.begin() + static_cast<std::ptrdiff_t>(0.99 * (level.size() - 1));
  std::nth_element(level.begin(), q, level.end());
  if (!(*q > 0.0f)) return 1.0;
  const double k = 0.9 / *q;
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < colours; ++c) {
      float& p = image.pixels[i * image.channels + c];
      p = static_cast<float>(std::min(1.0, p * k));
    }
  return k;
}

}  // namespace dc::volume
