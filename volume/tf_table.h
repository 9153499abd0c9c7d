// A transfer function baked into lookup tables for one sample step (seed 004 §5.2.2):
// opacity-weighted colour (α·rgb, α), linear between entries, indexed by the volume's
// stored value (its value scaling folded into the index), so the ray caster's inner loop
// does one multiply-add and two loads per lookup.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "volume/sampler.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume {

class TfTable {
 public:
  static constexpr int kDefaultSize = 4096;

  // Covers the physical value range [lo, hi] of the volume whose stored values map to
  // physical ones by `scaling`; `stepRatio` = Δs/Δs₀ for the opacity correction.
  TfTable(const TransferFunction& tf, const ValueScaling& scaling, double lo, double hi,
          double stepRatio, int size = kDefaultSize);

  [[nodiscard]] DC_HOT_INLINE float indexOfStored(float stored) const {
    return stored * indexScale_ + indexBias_;
  }
  // Premultiplied RGBA with opacity corrected for the step.
  [[nodiscard]] DC_HOT_INLINE glm::vec4 corrected(float index) const {
    return lerp(corrected_, index);
  }
  // Premultiplied RGBA at the reference spacing (MIP, MinIP, additive, pre-classification).
  [[nodiscard]] DC_HOT_INLINE glm::vec4 reference(float index) const {
    return lerp(reference_, index);
  }
  // Whether any value in [storedLo, storedHi] has non-zero opacity (exact for the table:
  // it checks every entry whose linear pieces reach into the interval).
  [[nodiscard]] bool anyVisible(float storedLo, float storedHi) const;
  [[nodiscard]] double stepRatio() const { return stepRatio_; }
  [[nodiscard]] float physical(float stored) const { return stored * slope_ + intercept_; }
  // The tables as flat premultiplied RGBA floats (4 per entry, one padding entry) and the
  // index mapping, for the packet ray march's gathers.
  [[nodiscard]] const float* correctedData() const { return &corrected_.front().x; }
  [[nodiscard]] const float* referenceData() const { return &reference_.front().x; }
  [[nodiscard]] float indexScale() const { return indexScale_; }
  [[nodiscard]] float indexBias() const { return indexBias_; }
  [[nodiscard]] float maxIndex() const { return maxIndex_; }

 private:
  [[nodiscard]] DC_HOT_INLINE glm::vec4 lerp(const std::vector<glm::vec4>& t, float index) const {
    const float x = index < 0.0f ? 0.0f : (index > maxIndex_ ? maxIndex_ : index);
    const int i = static_cast<int>(x);
    const float f = x - static_cast<float>(i);
    return t[i] + (t[i + 1] - t[i]) * f;  // t has one padding entry at the end
  }

  std::vector<glm::vec4> corrected_, reference_;
  std::vector<int> visiblePrefix_;  // visiblePrefix_[i] = entries with α > 0 among [0, i)
  float indexScale_ = 0, indexBias_ = 0, maxIndex_ = 0;
  float slope_ = 1, intercept_ = 0;
  double stepRatio_ = 1;
};

}  // namespace dc::volume
