#include "volume/volume.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>

#include <glm/gtc/matrix_transform.hpp>

#include "volume/base/format.h"

namespace dc::volume {

std::size_t bytesPerVoxel(ScalarType type) {
  switch (type) {
    case ScalarType::kU8:
      return 1;
    case ScalarType::kI16:
    case ScalarType::kU16:
      return 2;
    case ScalarType::kF32:
      return 4;
  }
  return 1;
}

std::string_view toString(ScalarType type) {
  return toName(kScalarTypeNames, type);
}

std::optional<ScalarType> parseScalarType(std::string_view name) {
  return parseName(kScalarTypeNames, name);
}

void assertScalarType(bool ok, ScalarType have, std::string_view want) {
  if (ok) return;
  std::fprintf(stderr, "internal error: volume holds %s, accessed as %.*s\n",
               std::string(toString(have)).c_str(), static_cast<int>(want.size()), want.data());
  std::abort();
}

Result<std::uint64_t> Volume::checkedByteSize(const Dims& dims, ScalarType type,
                                              std::string_view what) {
  std::string source = what.empty() ? std::string("volume") : std::string(what);
  for (auto d : dims) {
    if (d <= 0) {
      return badInput(source, strf("dimensions %lldx%lldx%lld must all be positive",
                                   (long long)dims[0], (long long)dims[1], (long long)dims[2]));
    }
  }
  std::uint64_t bytes = bytesPerVoxel(type);
  for (auto d : dims) {
    if (__builtin_mul_overflow(bytes, static_cast<std::uint64_t>(d), &bytes)) {
      return badInput(source, strf("dimensions %lldx%lldx%lld overflow the voxel count",
                                   (long long)dims[0], (long long)dims[1], (long long)dims[2]));
    }
  }
  if (bytes > kMaxVolumeBytes) {
    return badInput(source,
                    strf("dimensions %lldx%lldx%lld need %.1f GiB, more than the %llu GiB "
                         "a volume may take",
                         (long long)dims[0], (long long)dims[1], (long long)dims[2],
                         bytes / 1073741824.0, (unsigned long long)(kMaxVolumeBytes >> 30)));
  }
  return bytes;
}

Result<Volume> Volume::allocate(const Dims& dims, ScalarType type, std::string_view what) {
  auto checked = checkedByteSize(dims, type, what);
  if (!checked) return std::unexpected(checked.error());
  const std::uint64_t bytes = *checked;
  const std::string source = what.empty() ? std::string("volume") : std::string(what);
  Volume v;
  try {
    v.data_ = std::make_unique_for_overwrite<std::byte[]>(bytes);
  } catch (const std::bad_alloc&) {
    return ioError(source, strf("cannot allocate %.1f MiB for the voxels", bytes / 1048576.0));
  }
  v.dims_ = dims;
  v.type_ = type;
  return v;
}

Volume Volume::clone() const {
  Volume v;
  v.dims_ = dims_;
  v.type_ = type_;
  v.worldFromVoxel_ = worldFromVoxel_;
  v.patientOriented_ = patientOriented_;
  v.phantom_ = phantom_;
  v.scaling_ = scaling_;
  v.range_ = range_;
  v.nonFinite_ = nonFinite_;
  if (data_) {
    v.data_ = std::make_unique_for_overwrite<std::byte[]>(byteSize());
    std::memcpy(v.data_.get(), data_.get(), byteSize());
  }
  return v;
}

void Volume::setSpacingOrigin(const glm::dvec3& spacing, const glm::dvec3& origin) {
  worldFromVoxel_ = glm::scale(glm::translate(glm::dmat4(1.0), origin), spacing);
}

glm::dvec3 Volume::spacing() const {
  return {glm::length(glm::dvec3(worldFromVoxel_[0])), glm::length(glm::dvec3(worldFromVoxel_[1])),
          glm::length(glm::dvec3(worldFromVoxel_[2]))};
}

double Volume::storedAt(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const auto n = index(i, j, k);
  return visitVoxels(*this, [n](auto voxels) { return static_cast<double>(voxels[n]); });
}

std::array<double, 2> Volume::valueRange() const {
  if (!range_) {
    struct Pass {
      double lo, hi;
      std::int64_t nonFinite;
    };
    const Pass p = visitVoxels(*this, [](auto voxels) {
      using T = typename decltype(voxels)::value_type;
      T mn = std::numeric_limits<T>::max(), mx = std::numeric_limits<T>::lowest();
      std::int64_t bad = 0;
      for (T x : voxels) {
        if constexpr (std::is_floating_point_v<T>) {
          if (!std::isfinite(x)) {
            ++bad;
            continue;
          }
        }
        mn = std::min(mn, x);
        mx = std::max(mx, x);
      }
      if (static_cast<std::size_t>(bad) == voxels.size()) return Pass{0.0, 0.0, bad};
      return Pass{static_cast<double>(mn), static_cast<double>(mx), bad};
    });
    double a = scaling_.apply(p.lo), b = scaling_.apply(p.hi);
    range_ = std::array<double, 2>{std::min(a, b), std::max(a, b)};
    nonFinite_ = p.nonFinite;
  }
  return *range_;
}

std::int64_t Volume::nonFiniteCount() const {
  if (!range_) (void)valueRange();
  return nonFinite_;
}

Result<void> requireFiniteVoxel(const Volume& v, std::string_view source) {
  if (!v.empty() && v.nonFiniteCount() == v.voxelCount())
    return badInput(source.empty() ? "volume" : source,
                    strf("no finite voxel (all %lld are NaN or infinite): nothing to show",
                         static_cast<long long>(v.voxelCount())));
  return {};
}

std::array<glm::dvec3, 2> Volume::worldBounds() const {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (int c = 0; c < 8; ++c) {
    glm::dvec4 v((c & 1) ? dims_[0] - 0.5 : -0.5, (c & 2) ? dims_[1] - 0.5 : -0.5,
                 (c & 4) ? dims_[2] - 0.5 : -0.5, 1.0);
    glm::dvec3 w(worldFromVoxel_ * v);
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  return {lo, hi};
}

glm::dvec3 Volume::unitFromVoxel(const glm::dvec3& voxel) const {
  return (voxel + 0.5) / glm::dvec3(dims_[0], dims_[1], dims_[2]);
}

glm::dvec3 Volume::voxelFromUnit(const glm::dvec3& unit) const {
  return unit * glm::dvec3(dims_[0], dims_[1], dims_[2]) - 0.5;
}

}  // namespace dc::volume
