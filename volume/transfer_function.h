// Piecewise-linear colour and opacity over the physical value range (seed 004 §5.2.2).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/result.h"

namespace dc::volume {

struct ColourPoint {
  double value;
  glm::dvec3 rgb;  // [0, 1]
};
struct OpacityPoint {
  double value;
  double alpha;  // [0, 1], per reference sample spacing
};

// The units a preset's values are stated in: Hounsfield units (CT and the head phantom,
// applied through the volume's mapping to HU) or a relative scale (0 at the background level,
// 1 at the 98th percentile of the body's values: MR, PET and other scalar data).
enum class PresetUnits { kHounsfield, kRelative };
struct PresetInfo {
  std::string name;
  PresetUnits units;
  std::string description;
};
[[nodiscard]] const std::vector<PresetInfo>& presetInfos();

class TransferFunction {
 public:
  TransferFunction() = default;
  // Points are sorted by value; outside the first/last point the end values hold.
  TransferFunction(std::vector<ColourPoint> colour, std::vector<OpacityPoint> opacity,
                   double referenceSpacing = 1.0);

  [[nodiscard]] glm::dvec3 colour(double value) const;
  [[nodiscard]] double opacity(double value) const;
  // Opacity for a sample spacing ds: α' = 1 − (1 − α)^(ds/ds₀).
  [[nodiscard]] double opacity(double value, double sampleSpacing) const;

  // Sample spacing (world units) at which the opacities are stated.
  [[nodiscard]] double referenceSpacing() const { return referenceSpacing_; }
  void setReferenceSpacing(double ds0) { referenceSpacing_ = ds0; }
  // Lowest value with non-zero opacity (for empty-space skipping), +inf if none.
  [[nodiscard]] double firstVisibleValue() const;
  [[nodiscard]] const std::vector<ColourPoint>& colourPoints() const { return colour_; }
  [[nodiscard]] const std::vector<OpacityPoint>& opacityPoints() const { return opacity_; }

  // Premultiplied-free RGBA table of n entries over [lo, hi], opacity corrected for spacing.
  [[nodiscard]] std::vector<glm::vec4> bake(double lo, double hi, int n,
                                            double sampleSpacing) const;

  [[nodiscard]] std::string toJson() const;
  // {"colour": [[value, r, g, b]...], "opacity": [[value, alpha]...], "reference_spacing"}:
  // values in [-1e30, 1e30], r, g, b and alpha in [0, 1], reference_spacing in [1e-6, 1e6].
  // Errors name `file`.
  [[nodiscard]] static Result<TransferFunction> fromJson(std::string_view text,
                                                         std::string_view file = {});
  [[nodiscard]] static Result<TransferFunction> load(const std::string& path);
  // A preset in its own units (PresetInfo::units); volume/tf_fit.h fits it to a volume.
  [[nodiscard]] static Result<TransferFunction> preset(std::string_view name);
  [[nodiscard]] static std::vector<std::string> presetNames();
  // Every preset with one line each ("NAME  (UNITS) what it shows"), for --tf list and --help.
  [[nodiscard]] static std::string presetList();

  // The same function with every point's value v moved to scale·v + offset (scale > 0).
  [[nodiscard]] TransferFunction withValuesMapped(double scale, double offset) const;

 private:
  std::vector<ColourPoint> colour_;
  std::vector<OpacityPoint> opacity_;
  double referenceSpacing_ = 1.0;
};

// α' = 1 − (1 − α)^(ds/ds₀), exact at α = 1 and stable for tiny α (log1p/expm1).
[[nodiscard]] double correctOpacity(double alpha, double ratio);

}  // namespace dc::volume
