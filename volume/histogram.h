// Value histograms of a volume (seed 004 §5.2.3: the basis for choosing window cut-offs).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "volume/volume.h"

namespace dc::volume {

struct Histogram {
  double lo = 0.0;  // scaled value at the left edge of bin 0
  double hi = 0.0;  // scaled value at the right edge of the last bin
  std::vector<std::uint64_t> counts;
  std::uint64_t total = 0;

  [[nodiscard]] double binWidth() const { return counts.empty() ? 0.0 : (hi - lo) / counts.size(); }
  // Value below which the fraction q ∈ [0, 1] of the voxels lie (linear within a bin).
  [[nodiscard]] double quantile(double q) const;
  // Mean and standard deviation estimated from bin centres.
  [[nodiscard]] double mean() const;
};

// Exact percentiles of the voxels' scaled values, as numpy.percentile's default ("linear": the
// sorted values interpolated at index q·(n − 1)), one per q ∈ [0, 1] in `qs`. Non-finite values
// are left out; NaN for each q when no voxel is finite. Integer volumes are counted exactly per
// stored value; float volumes are selected with nth_element on a copy.
[[nodiscard]] std::vector<double> voxelPercentiles(const Volume& volume,
                                                   std::span<const double> qs);

// bins ≥ 1 equal-width bins over the volume's scaled value range (or [lo, hi] if given).
[[nodiscard]] Histogram computeHistogram(const Volume& volume, int bins);
[[nodiscard]] Histogram computeHistogram(const Volume& volume, int bins, double lo, double hi);

}  // namespace dc::volume
