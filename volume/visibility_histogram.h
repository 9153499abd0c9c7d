// Seed 003's region of interest and visibility histograms, as plain functions: the ROI mask
// from a window g on the co-registered functional volume (§III-A, box or trapezoid) or a
// geometric ellipsoid (the paper's brain case), its connected parts, its conservative screen
// footprint, and the bins of the visibility histogram over the intensities of interest (§VI).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"
#include "volume/volume_pair.h"

namespace dc::volume {

// g of §III-A: 1 on [lo, hi], falling linearly to 0 over `ramp` beyond each end (a trapezoid;
// ramp 0 is the box filter's clear-cut shape).
struct FunctionalWindow {
  double lo = 0, hi = 0, ramp = 0;
  [[nodiscard]] float weight(float v) const {
    if (!(v == v)) return 0.0f;  // NaN: no functional signal
    const auto flo = static_cast<float>(lo), fhi = static_cast<float>(hi);
    if (v >= flo && v <= fhi) return 1.0f;
    if (!(ramp > 0.0)) return 0.0f;
    const float d = v < flo ? flo - v : v - fhi;
    return std::max(0.0f, 1.0f - d / static_cast<float>(ramp));
  }
  bool operator==(const FunctionalWindow&) const = default;
};

// A sample belongs to the ROI where its membership is at least this (g's half height).
inline constexpr float kRoiMembership = 0.5f;

// The ROI on the marched (first) volume's grid: per voxel the label of its connected part
// (6-neighbours; 0 outside), and a coarse block mask (a block is set where a voxel in it or
// next to it is in the ROI, so a trilinear sample in an unset block is outside).
class RoiMask {
 public:
  static constexpr int kBlock = 8;

  // Voxels of pair.first() whose functional value (pair.second()) has g ≥ ½.
  [[nodiscard]] static RoiMask fromFunctional(const VolumePair& pair, const FunctionalWindow& g);
  // Voxels inside the ellipsoid (centre and radii in the unit cube of the volume's box).
  [[nodiscard]] static RoiMask fromEllipsoid(const Volume& volume, const glm::dvec3& centreUnit,
                                             const glm::dvec3& radiiUnit);

  [[nodiscard]] bool empty() const { return voxels_.empty() || parts_.empty(); }
  [[nodiscard]] int parts() const { return static_cast<int>(parts_.size()); }
  [[nodiscard]] std::int64_t partVoxels(int label) const { return parts_[label - 1]; }
  [[nodiscard]] std::int64_t voxelCount() const;
  // The label at voxel (i, j, k), 0 outside the grid or the ROI.
  [[nodiscard]] int labelAt(std::int64_t i, std::int64_t j, std::int64_t k) const;
  // A label among the eight voxels around a voxel position (0 if none is in the ROI).
  [[nodiscard]] int labelNear(const glm::vec3& voxel) const;
  [[nodiscard]] bool blockMayHold(const glm::vec3& voxel) const;

  // Pixels whose ray may meet the ROI for this camera (1) and the others (0), row-major: the
  // screen boxes of the set blocks' corners; the whole screen when a block reaches behind the
  // eye.
  [[nodiscard]] std::vector<std::uint8_t> footprint(const Volume& volume,
                                                    const Camera& camera) const;

 private:
  void label();
  void buildBlocks();

  Dims dims_{0, 0, 0};
  std::vector<std::int32_t> voxels_;  // 1 in the ROI before label(), then the part's label
  std::vector<std::int64_t> parts_;   // voxels per part, label − 1
  glm::ivec3 blocks_{0};
  std::vector<std::uint8_t> blockSet_;
};

// The histogram's bins over the intensities of interest (§VI: "keep the bins close to the
// intensities of interest"): from the lowest to the highest value where the transfer
// function's opacity is non-zero, clipped to the data's range.
struct HistogramBins {
  double lo = 0, hi = 1;
  int count = 16;
  [[nodiscard]] static HistogramBins ofInterest(const TransferFunction& tf, const Volume& v,
                                                int count);
  [[nodiscard]] int binOf(float value) const {
    const float x = (value - static_cast<float>(lo)) * scale_;
    if (!(x > 0.0f)) return 0;
    const int b = static_cast<int>(x);
    return b < count ? b : count - 1;
  }

 private:
  float scale_ = 16.0f;
};

// (1 − VH)^e of eq. 5 for one normalised bin, with VH clamped to [0, 1] (e = 0 leaves the
// opacity as it is, also for VH = 1).
[[nodiscard]] float modulationFactor(double vh, double exponent);

// α' of eq. 5 for a sample whose opacity α was corrected from the transfer function's reference
// spacing by 1 − (1 − α_ref)^r: the reference opacity is scaled by f, then corrected again, so
// that the modulated image converges as the step shrinks. Premultiplied RGBA.
[[nodiscard]] glm::vec4 modulateOpacity(const glm::vec4& rgba, float f, float r);

}  // namespace dc::volume
