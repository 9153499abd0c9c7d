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
  switch (m) {
    case CompositeMode::kDvr:
      return "dvr";
    case CompositeMode::kMip:
      return "mip";
    case CompositeMode::kMinip:
      return "minip";
    case CompositeMode::kAdditive:
      break;
  }
  return "additive";
}

std::string_view toString(Classification c) {
  return c == Classification::kPre ? "pre" : "post";
}

std::string_view toString(DepthCue d) {
  switch (d) {
    case DepthCue::kNone:
      return "none";
    case DepthCue::kChromo:
      return "chromo";
    case DepthCue::kAtmos:
      break;
  }
  return "atmos";
}

std::optional<CompositeMode> parseCompositeMode(std::string_view s) {
  for (auto m : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kMinip,
                 CompositeMode::kAdditive}) {
    if (s == toString(m)) return m;
  }
  return std::nullopt;
}

std::optional<Classification> parseClassification(std::string_view s) {
  if (s == "pre") return Classification::kPre;
  if (s == "post") return Classification::kPost;
  return std::nullopt;
}

std::optional<DepthCue> parseDepthCue(std::string_view s) {
  for (auto d : {DepthCue::kNone, DepthCue::kChromo, DepthCue::kAtmos}) {
    if (s == toString(d)) return d;
  }
  return std::nullopt;
}

}  // namespace dc::volume
