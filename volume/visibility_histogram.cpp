#include "volume/visibility_histogram.h"

#include <cmath>
#include <limits>

namespace dc::volume {
namespace {

std::vector<std::int32_t> maskFrom(const Volume& v, auto&& inside) {
  const Dims& d = v.dims();
  std::vector<std::int32_t> m(static_cast<std::size_t>(v.voxelCount()), 0);
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        m[static_cast<std::size_t>(v.index(i, j, k))] = inside(i, j, k) ? 1 : 0;
  return m;
}

}  // namespace

RoiMask RoiMask::fromFunctional(const VolumePair& pair, const FunctionalWindow& g) {
  const Volume& v = pair.first();
  const glm::dmat4& worldFromVoxel = v.worldFromVoxel();
  RoiMask m;
  m.dims_ = v.dims();
  m.voxels_ = maskFrom(v, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const glm::vec3 p(static_cast<float>(i), static_cast<float>(j), static_cast<float>(k));
    const glm::vec3 w(worldFromVoxel * glm::dvec4(i, j, k, 1.0));
    return g.weight(pair.secondValue(p, w)) >= kRoiMembership;
  });
  m.label();
  m.buildBlocks();
  return m;
}

RoiMask RoiMask::fromEllipsoid(const Volume& volume, const glm::dvec3& centreUnit,
                               const glm::dvec3& radiiUnit) {
  RoiMask m;
  m.dims_ = volume.dims();
  const bool degenerate = !(radiiUnit.x > 0.0 && radiiUnit.y > 0.0 && radiiUnit.z > 0.0);
  m.voxels_ = maskFrom(volume, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    if (degenerate) return false;
    const glm::dvec3 q = (volume.unitFromVoxel(glm::dvec3(i, j, k)) - centreUnit) / radiiUnit;
    return glm::dot(q, q) <= 1.0;
  });
  m.label();
  m.buildBlocks();
  return m;
}

// Connected parts by a breadth-first flood over the 6-neighbours.
void RoiMask::label() {
  const std::int64_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
  std::vector<std::int64_t> queue;
  std::int32_t next = 1;
  for (std::int64_t start = 0; start < static_cast<std::int64_t>(voxels_.size()); ++start) {
    if (voxels_[start] != 1) continue;
    // Labels start at 2 while flooding so that unvisited voxels (1) stay distinct; shifted
    // down by one at the end.
    const std::int32_t lab = ++next;
    voxels_[start] = lab;
    queue.assign(1, start);
    std::int64_t count = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::int64_t at = queue[q];
      ++count;
      const std::int64_t i = at % nx, j = (at / nx) % ny, k = at / (nx * ny);
      const std::int64_t nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                     {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= nx || n[1] >= ny || n[2] >= nz) continue;
        const std::int64_t id = n[0] + nx * (n[1] + ny * n[2]);
        if (voxels_[id] != 1) continue;
        voxels_[id] = lab;
        queue.push_back(id);
      }
    }
    parts_.push_back(count);
  }
  for (auto& x : voxels_)
    if (x > 1) --x;
}

void RoiMask::buildBlocks() {
  for (int a = 0; a < 3; ++a) blocks_[a] = static_cast<int>((dims_[a] + kBlock - 1) / kBlock) + 1;
  blockSet_.assign(static_cast<std::size_t>(blocks_.x) * blocks_.y * blocks_.z, 0);
  const std::int64_t nx = dims_[0], ny = dims_[1];
  for (std::int64_t id = 0; id < static_cast<std::int64_t>(voxels_.size()); ++id) {
    if (voxels_[id] == 0) continue;
    const std::int64_t i = id % nx, j = (id / nx) % ny, k = id / (nx * ny);
    // The voxel and its neighbours, as blocks of voxel position + ½ (so that −½ is block 0).
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const std::int64_t b[3] = {(i + di + 1) / kBlock, (j + dj + 1) / kBlock,
                                     (k + dk + 1) / kBlock};
          if (b[0] < 0 || b[1] < 0 || b[2] < 0 || b[0] >= blocks_.x || b[1] >= blocks_.y ||
              b[2] >= blocks_.z)
            continue;
          blockSet_[static_cast<std::size_t>(b[0] + blocks_.x * (b[1] + blocks_.y * b[2]))] = 1;
        }
  }
}

std::int64_t RoiMask::voxelCount() const {
  std::int64_t n = 0;
  for (std::int64_t c : parts_) n += c;
  return n;
}

int RoiMask::labelAt(std::int64_t i, std::int64_t j, std::int64_t k) const {
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return 0;
  return voxels_[static_cast<std::size_t>(i + dims_[0] * (j + dims_[1] * k))];
}

int RoiMask::labelNear(const glm::vec3& voxel) const {
  const auto i = static_cast<std::int64_t>(std::floor(voxel.x));
  const auto j = static_cast<std::int64_t>(std::floor(voxel.y));
  const auto k = static_cast<std::int64_t>(std::floor(voxel.z));
  int best = 0;
  float bestD = std::numeric_limits<float>::infinity();
  for (int c = 0; c < 8; ++c) {
    const std::int64_t ii = i + (c & 1), jj = j + ((c >> 1) & 1), kk = k + ((c >> 2) & 1);
    const int l = labelAt(ii, jj, kk);
    if (l == 0) continue;
    const glm::vec3 d =
        voxel - glm::vec3(static_cast<float>(ii), static_cast<float>(jj), static_cast<float>(kk));
    if (glm::dot(d, d) < bestD) {
      bestD = glm::dot(d, d);
      best = l;
    }
  }
  return best;
}

bool RoiMask::blockMayHold(const glm::vec3& voxel) const {
  const float s = 1.0f / static_cast<float>(kBlock);
  const float x = (voxel.x + 0.5f) * s, y = (voxel.y + 0.5f) * s, z = (voxel.z + 0.5f) * s;
  if (!(x >= 0.0f && y >= 0.0f && z >= 0.0f)) return false;
  const int bx = static_cast<int>(x), by = static_cast<int>(y), bz = static_cast<int>(z);
  if (bx >= blocks_.x || by >= blocks_.y || bz >= blocks_.z) return false;
  return blockSet_[static_cast<std::size_t>(bx + blocks_.x * (by + blocks_.y * bz))] != 0;
}

std::vector<std::uint8_t> RoiMask::footprint(const Volume& volume, const Camera& camera) const {
  const int w = camera.width, h = camera.height;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * h, 0);
  if (empty()) return out;
  const glm::dmat4& worldFromVoxel = volume.worldFromVoxel();
  for (int bz = 0; bz < blocks_.z; ++bz)
    for (int by = 0; by < blocks_.y; ++by)
      for (int bx = 0; bx < blocks_.x; ++bx) {
        if (!blockSet_[static_cast<std::size_t>(bx + blocks_.x * (by + blocks_.y * bz))]) continue;
        double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
        bool behind = false;
        for (int c = 0; c < 8; ++c) {
          const glm::dvec3 voxel(static_cast<double>(bx + (c & 1)) * kBlock - 0.5,
                                 static_cast<double>(by + ((c >> 1) & 1)) * kBlock - 0.5,
                                 static_cast<double>(bz + ((c >> 2) & 1)) * kBlock - 0.5);
          const glm::dvec3 p =
              camera.pixelFromWorld(glm::dvec3(worldFromVoxel * glm::dvec4(voxel, 1.0)));
          if (!camera.isOrthographic() && !(p.z > 1e-9)) behind = true;
          x0 = std::min(x0, p.x);
          x1 = std::max(x1, p.x);
          y0 = std::min(y0, p.y);
          y1 = std::max(y1, p.y);
        }
        if (behind) {
          std::fill(out.begin(), out.end(), 1);
          return out;
        }
        const int ix0 = std::max(0, static_cast<int>(std::floor(x0)) - 1);
        const int iy0 = std::max(0, static_cast<int>(std::floor(y0)) - 1);
        const int ix1 = std::min(w - 1, static_cast<int>(std::ceil(std::min(x1, 1e9))) + 1);
        const int iy1 = std::min(h - 1, static_cast<int>(std::ceil(std::min(y1, 1e9))) + 1);
        for (int y = iy0; y <= iy1; ++y)
          for (int x = ix0; x <= ix1; ++x) out[static_cast<std::size_t>(y) * w + x] = 1;
      }
  return out;
}

HistogramBins HistogramBins::ofInterest(const TransferFunction& tf, const Volume& v, int count) {
  const auto range = v.valueRange();
  const auto& pts = tf.opacityPoints();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!(pts[i].alpha > 0.0)) continue;
    // Opacity rises from the previous point and falls to the next one.
    lo = std::min(lo, i > 0 ? pts[i - 1].value : pts[i].value);
    hi = std::max(hi, i + 1 < pts.size() ? pts[i + 1].value : pts[i].value);
    if (i == 0) lo = -std::numeric_limits<double>::infinity();
    if (i + 1 == pts.size()) hi = std::numeric_limits<double>::infinity();
  }
  HistogramBins b;
  b.count = count;
  b.lo = std::max(lo, range[0]);
  b.hi = std::min(hi, range[1]);
  if (!(b.hi > b.lo)) {  // nothing visible (or a constant volume): the data's range
    b.lo = range[0];
    b.hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  }
  b.scale_ = static_cast<float>(count / (b.hi - b.lo));
  return b;
}

float modulationFactor(double vh, double exponent) {
  if (!(exponent > 0.0)) return 1.0f;
  const double keep = std::clamp(1.0 - vh, 0.0, 1.0);
  return static_cast<float>(std::pow(keep, exponent));
}

glm::vec4 modulateOpacity(const glm::vec4& rgba, float f, float r) {
  if (f >= 1.0f || !(rgba.a > 0.0f)) return rgba;
  if (!(f > 0.0f) || !(r > 0.0f)) return glm::vec4(0.0f);
  // seed 003 eq. 5 on the reference opacity: α_ref = 1 − (1 − α)^(1/r), α' = 1 − (1 − f·α_ref)^r.
  const float aRef = rgba.a >= 1.0f ? 1.0f : -std::expm1(std::log1p(-rgba.a) / r);
  const float a = -std::expm1(r * std::log1p(-f * aRef));
  return rgba * (a / rgba.a);
}

}  // namespace dc::volume
