#include "volume/volume_info.h"

#include <array>

#include <nlohmann/json.hpp>

#include "volume/histogram.h"

namespace dc::volume {

nlohmann::json volumeInfo(const Volume& volume) {
  nlohmann::json j;
  const auto& d = volume.dims();
  j["dims"] = {d[0], d[1], d[2]};
  const auto sp = volume.spacing();
  j["spacing"] = {sp.x, sp.y, sp.z};
  j["scalar_type"] = std::string(toString(volume.type()));
  j["scaling"] = {{"slope", volume.scaling().slope}, {"intercept", volume.scaling().intercept}};
  auto [lo, hi] = volume.valueRange();
  // Non-finite voxels lie outside the data (README, "Volumes"): counted, never in a range.
  const std::int64_t nonFinite = volume.nonFiniteCount();
  const bool anyFinite = nonFinite < volume.voxelCount();
  j["value_range"] = anyFinite ? nlohmann::json{lo, hi} : nlohmann::json(nullptr);
  j["non_finite_voxels"] = nonFinite;
  if (!anyFinite) j["note"] = "no finite voxel: every voxel is NaN or infinite";
  auto [bmin, bmax] = volume.worldBounds();
  j["world_bounds"] = {{"min", {bmin.x, bmin.y, bmin.z}}, {"max", {bmax.x, bmax.y, bmax.z}}};
  nlohmann::json m = nlohmann::json::array();
  const auto& w = volume.worldFromVoxel();
  for (int r = 0; r < 4; ++r) m.push_back({w[0][r], w[1][r], w[2][r], w[3][r]});
  j["world_from_voxel"] = m;
  j["bytes"] = volume.byteSize();
  const Histogram h = computeHistogram(volume, 64);
  nlohmann::json hj;
  hj["bins"] = h.counts.size();
  hj["lo"] = anyFinite ? nlohmann::json(h.lo) : nlohmann::json(nullptr);
  hj["hi"] = anyFinite ? nlohmann::json(h.hi) : nlohmann::json(nullptr);
  hj["mean"] = h.mean();
  // Exact (numpy.percentile's default), not read off the 64 bins: a volume that is mostly
  // background would otherwise report a median inside the first bin.
  constexpr std::array<double, 7> kQs{0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99};
  constexpr std::array<const char*, 7> kNames{"p1", "p5", "p25", "p50", "p75", "p95", "p99"};
  const std::vector<double> p = voxelPercentiles(volume, kQs);
  nlohmann::json pj = nlohmann::json::object();
  for (std::size_t i = 0; i < kQs.size(); ++i) pj[kNames[i]] = p[i];
  hj["percentiles"] = pj;
  hj["counts"] = h.counts;
  j["histogram"] = hj;
  return j;
}

}  // namespace dc::volume
