#include "volume/render_settings.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace dc::volume {

glm::dvec3 depthCueSpectrum(double t) {
  static constexpr std::array<glm::dvec3, 6> kStops{glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 0),
                                                    glm::dvec3(0, 1, 0), glm::dvec3(0, 1, 1),
                                                    glm::dvec3(0, 0, 1), glm::dvec3(0.5, 0, 1)};
  if (!(t > 0.0)) return kStops.front();  // also NaN
  if (t >= 1.0) return kStops.back();
  const double x = t * (kStops.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(x));
  const double f = x - static_cast<double>(i);
  return kStops[i] + (kStops[std::min(i + 1, kStops.size() - 1)] - kStops[i]) * f;
}

std::string_view toString(CompositeMode m) {
  return toName(kCompositeModeNames, m);
}

std::string_view toString(Classification c) {
  return toName(kClassificationNames, c);
}

std::string_view toString(DepthCue d) {
  return toName(kDepthCueNames, d);
}

std::optional<CompositeMode> parseCompositeMode(std::string_view s) {
  return parseName(kCompositeModeNames, s);
}

std::optional<Classification> parseClassification(std::string_view s) {
  return parseName(kClassificationNames, s);
}

std::optional<DepthCue> parseDepthCue(std::string_view s) {
  return parseName(kDepthCueNames, s);
}

}  // namespace dc::volume
