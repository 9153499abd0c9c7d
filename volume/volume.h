// The volume model: a 3D grid of scalars, its geometry in the world, and value scaling.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/base/enum_names.h"
#include "volume/base/result.h"

namespace dc::volume {

enum class ScalarType : std::uint8_t { kU8, kI16, kU16, kF32 };

[[nodiscard]] std::size_t bytesPerVoxel(ScalarType type);
inline constexpr EnumNames<ScalarType, 4> kScalarTypeNames{{
    {ScalarType::kU8, "u8"},
    {ScalarType::kI16, "i16"},
    {ScalarType::kU16, "u16"},
    {ScalarType::kF32, "f32"},
}};
[[nodiscard]] std::string_view toString(ScalarType type);
[[nodiscard]] std::optional<ScalarType> parseScalarType(std::string_view name);

using Dims = std::array<std::int64_t, 3>;

// Stored value v maps to the physical value slope·v + intercept (DICOM rescale, NIfTI scl_*).
struct ValueScaling {
  double slope = 1.0;
  double intercept = 0.0;
  [[nodiscard]] double apply(double stored) const { return slope * stored + intercept; }
};

// Upper limit on one volume's voxel storage; a header asking for more is refused as bad input
// rather than attempted (a corrupt header must not make us allocate terabytes).
inline constexpr std::uint64_t kMaxVolumeBytes = std::uint64_t{32} << 30;

// Voxel (i, j, k) has its centre at worldFromVoxel · (i, j, k, 1); x is fastest in memory.
// Move-only: voxel data is never copied behind the caller's back (clone() is explicit).
class Volume {
 public:
  Volume() = default;
  Volume(Volume&&) noexcept = default;
  Volume& operator=(Volume&&) noexcept = default;
  Volume(const Volume&) = delete;
  Volume& operator=(const Volume&) = delete;

  // Checks that every dimension is positive and that the byte size neither overflows nor
  // passes kMaxVolumeBytes; `what` names the source for the error message. Data is uninitialised.
  // allocate's checks alone: the byte size, for readers to check against their file first.
  [[nodiscard]] static Result<std::uint64_t> checkedByteSize(const Dims& dims, ScalarType type,
                                                             std::string_view what = {});
  [[nodiscard]] static Result<Volume> allocate(const Dims& dims, ScalarType type,
                                               std::string_view what = {});
  [[nodiscard]] Volume clone() const;

  [[nodiscard]] const Dims& dims() const { return dims_; }
  [[nodiscard]] std::int64_t voxelCount() const { return dims_[0] * dims_[1] * dims_[2]; }
  [[nodiscard]] ScalarType type() const { return type_; }
  [[nodiscard]] std::size_t byteSize() const { return voxelCount() * bytesPerVoxel(type_); }
  [[nodiscard]] bool empty() const { return !data_; }

  [[nodiscard]] const glm::dmat4& worldFromVoxel() const { return worldFromVoxel_; }
  void setWorldFromVoxel(const glm::dmat4& m) { worldFromVoxel_ = m; }
  // Axis-aligned geometry: worldFromVoxel = translate(origin) · scale(spacing).
  void setSpacingOrigin(const glm::dvec3& spacing, const glm::dvec3& origin = {});
  // Lengths of worldFromVoxel's first three columns.
  [[nodiscard]] glm::dvec3 spacing() const;
  // True when the file states the anatomical directions of the voxel axes (NIfTI sform/qform,
  // NRRD space, DICOM, MetaImage, a vtk.js direction), so that the world frame is the patient's
  // RAS; false for data without them (raw slices), whose patient frame is an assumption
  // (volume/patient_frame.h), and for built-in phantoms, which are no patient.
  [[nodiscard]] bool patientOriented() const { return patientOriented_; }
  void setPatientOriented(bool oriented) { patientOriented_ = oriented; }
  [[nodiscard]] bool isPhantom() const { return phantom_; }
  void setPhantom(bool phantom) { phantom_ = phantom; }

  [[nodiscard]] const ValueScaling& scaling() const { return scaling_; }
  void setScaling(const ValueScaling& s) {
    scaling_ = s;
    range_.reset();  // the cached range is in scaled values
  }

  [[nodiscard]] std::span<std::byte> bytes() { return {data_.get(), byteSize()}; }
  [[nodiscard]] std::span<const std::byte> bytes() const { return {data_.get(), byteSize()}; }
  template <class T>
  [[nodiscard]] std::span<T> voxels();
  template <class T>
  [[nodiscard]] std::span<const T> voxels() const;

  [[nodiscard]] std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i + dims_[0] * (j + dims_[1] * k);
  }
  [[nodiscard]] double storedAt(std::int64_t i, std::int64_t j, std::int64_t k) const;
  [[nodiscard]] double valueAt(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return scaling_.apply(storedAt(i, j, k));
  }

  // Min and max of the scaled values of the finite voxels (one pass over the data; cached);
  // {0, 0} when no voxel is finite.
  [[nodiscard]] std::array<double, 2> valueRange() const;
  // Voxels whose stored value is NaN or ±infinite (float volumes only). Policy: such a voxel
  // lies outside the data; every sample that interpolates from it contributes nothing
  // (README, "Volumes"). Computed in valueRange()'s pass and cached with it.
  [[nodiscard]] std::int64_t nonFiniteCount() const;

  // The world box covered by the voxel cells: voxel centres ± half a voxel, transformed.
  [[nodiscard]] std::array<glm::dvec3, 2> worldBounds() const;
  // Maps the cell box [−½, n−½]³ to the unit cube [0,1]³ (the study's normalisation).
  [[nodiscard]] glm::dvec3 unitFromVoxel(const glm::dvec3& voxel) const;
  [[nodiscard]] glm::dvec3 voxelFromUnit(const glm::dvec3& unit) const;

 private:
  Dims dims_{0, 0, 0};
  ScalarType type_ = ScalarType::kU8;
  glm::dmat4 worldFromVoxel_{1.0};
  bool patientOriented_ = false;
  bool phantom_ = false;
  ValueScaling scaling_;
  std::unique_ptr<std::byte[]> data_;
  mutable std::optional<std::array<double, 2>> range_;
  mutable std::int64_t nonFinite_ = 0;  // valid while range_ is set
};

// Bad input naming `source` when no voxel of v is finite: nothing to render or project.
[[nodiscard]] Result<void> requireFiniteVoxel(const Volume& v, std::string_view source);

template <class T>
constexpr bool matchesScalar(ScalarType t) {
  if constexpr (std::is_same_v<T, std::uint8_t>) return t == ScalarType::kU8;
  if constexpr (std::is_same_v<T, std::int16_t>) return t == ScalarType::kI16;
  if constexpr (std::is_same_v<T, std::uint16_t>) return t == ScalarType::kU16;
  if constexpr (std::is_same_v<T, float>) return t == ScalarType::kF32;
  return false;
}

void assertScalarType(bool ok, ScalarType have, std::string_view want);

template <class T>
std::span<T> Volume::voxels() {
  assertScalarType(matchesScalar<std::remove_const_t<T>>(type_), type_, typeid(T).name());
  return {reinterpret_cast<T*>(data_.get()), static_cast<std::size_t>(voxelCount())};
}

template <class T>
std::span<const T> Volume::voxels() const {
  assertScalarType(matchesScalar<std::remove_const_t<T>>(type_), type_, typeid(T).name());
  return {reinterpret_cast<const T*>(data_.get()), static_cast<std::size_t>(voxelCount())};
}

// Calls f(span<const T>) with the voxels in their stored type.
template <class F>
decltype(auto) visitVoxels(const Volume& v, F&& f) {
  switch (v.type()) {
    case ScalarType::kU8:
      return f(v.voxels<std::uint8_t>());
    case ScalarType::kI16:
      return f(v.voxels<std::int16_t>());
    case ScalarType::kU16:
      return f(v.voxels<std::uint16_t>());
    case ScalarType::kF32:
      break;
  }
  return f(v.voxels<float>());
}

}  // namespace dc::volume
