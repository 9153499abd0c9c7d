// What a volume's values mean (issue 13): CT in Hounsfield units, CT in other units mapped to
// HU by an affine map found from its histogram, or other scalar data (MR, PET, statistics)
// described by robust percentiles of the voxels inside the body. Plain functions of the
// histogram, so that every decision is testable without a renderer.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "volume/base/enum_names.h"
#include "volume/histogram.h"
#include "volume/volume.h"

namespace dc::volume {

enum class UnitKind { kHounsfield, kCtMapped, kScalar };
inline constexpr EnumNames<UnitKind, 3> kUnitKindNames{{
    {UnitKind::kHounsfield, "ct-hu"},
    {UnitKind::kCtMapped, "ct-mapped"},
    {UnitKind::kScalar, "scalar"},
}};
[[nodiscard]] std::string_view toString(UnitKind k);

// All values are physical (the file's rescale applied). The body is every value outside the
// background interval [backgroundLo, backgroundHi).
struct DataUnits {
  UnitKind kind = UnitKind::kScalar;
  // HU = huPerValue·value + huOffset (identity for ct-hu, unused for scalar data).
  double huPerValue = 1.0, huOffset = 0.0;
  double background = 0.0;  // the air or padding level
  double backgroundLo = 0.0, backgroundHi = 0.0;
  double bodyFraction = 0.0;  // of the finite voxels
  // Percentiles 2, 50 and 98 of the body's values, and its histogram peak (CT: soft tissue).
  double bodyP02 = 0.0, bodyP50 = 0.0, bodyP98 = 0.0, bodyPeak = 0.0;
  std::string basis;  // why this was decided, in words

  [[nodiscard]] bool isCt() const { return kind != UnitKind::kScalar; }
  [[nodiscard]] bool inBody(double value) const {
    return value < backgroundLo || value >= backgroundHi;
  }
  [[nodiscard]] double toHu(double value) const { return huPerValue * value + huOffset; }
  [[nodiscard]] double fromHu(double hu) const { return (hu - huOffset) / huPerValue; }
  // Scalar data on a relative scale: 0 at the background level, 1 at the body's 98th percentile.
  [[nodiscard]] double fromRelative(double t) const {
    return background + t * (bodyP98 - background);
  }
};

// Decides from a histogram of the physical values (fine bins over the whole range).
[[nodiscard]] DataUnits detectDataUnits(const Histogram& h);
// Over the volume's finite voxels (a 2048-bin histogram); notes a header rescale in `basis`.
[[nodiscard]] DataUnits detectDataUnits(const Volume& v);

// One line for stderr: "SOURCE: ct-mapped (HU = 1.02·v − 1027; air peak 26, ...)".
[[nodiscard]] std::string describe(const DataUnits& u);
[[nodiscard]] nlohmann::json toJson(const DataUnits& u);

// A float copy of v whose voxels outside the body, or within two voxels of its surface, are
// NaN (outside the data for every renderer), so that MinIP looks at the body's inside and
// neither at the air around it nor at the partial-volume skin that every ray crosses.
[[nodiscard]] Result<Volume> bodyOnly(const Volume& v, const DataUnits& u);

}  // namespace dc::volume
