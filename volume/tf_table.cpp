#include "volume/tf_table.h"

#include <algorithm>
#include <cmath>

namespace dc::volume {

TfTable::TfTable(const TransferFunction& tf, const ValueScaling& scaling, double lo, double hi,
                 double stepRatio, int size)
    : slope_(static_cast<float>(scaling.slope)),
      intercept_(static_cast<float>(scaling.intercept)),
      stepRatio_(stepRatio) {
  const int n = std::max(size, 2);
  if (!(hi > lo)) hi = lo + 1.0;  // constant volume: any span holds its one value
  corrected_.resize(n + 1);
  reference_.resize(n + 1);
  visiblePrefix_.assign(n + 2, 0);
  for (int i = 0; i < n; ++i) {
    const double v = lo + (hi - lo) * i / (n - 1);
    const glm::dvec3 c = tf.colour(v);
    const double a = tf.opacity(v);
    const double ac = correctOpacity(a, stepRatio);  // seed 004 §5.2.2: α' = 1 − (1 − α)^(Δs/Δs₀)
    reference_[i] = glm::vec4(glm::vec3(c * a), static_cast<float>(a));
    corrected_[i] = glm::vec4(glm::vec3(c * ac), static_cast<float>(ac));
    visiblePrefix_[i + 1] = visiblePrefix_[i] + (a > 0.0 ? 1 : 0);
  }
  corrected_[n] = corrected_[n - 1];
  reference_[n] = reference_[n - 1];
  visiblePrefix_[n + 1] = visiblePrefix_[n];
  maxIndex_ = static_cast<float>(n - 1);
  // index = (physical − lo)·(n − 1)/(hi − lo), physical = slope·stored + intercept.
  const double k = (n - 1) / (hi - lo);
  indexScale_ = static_cast<float>(scaling.slope * k);
  indexBias_ = static_cast<float>((scaling.intercept - lo) * k);
}

bool TfTable::anyVisible(float storedLo, float storedHi) const {
  float a = indexOfStored(storedLo), b = indexOfStored(storedHi);
  if (a > b) std::swap(a, b);  // a negative slope reverses the order
  const int last = static_cast<int>(maxIndex_);
  const int i0 = std::clamp(static_cast<int>(std::floor(a)), 0, last);
  const int i1 = std::clamp(static_cast<int>(std::ceil(b)), 0, last);
  return visiblePrefix_[i1 + 1] - visiblePrefix_[i0] > 0;
}

}  // namespace dc::volume
