// Every real volume in ../shared/data/volumes read against its README's dims, types, spacing
// and value ranges.
#include "volume/volume_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "volume/histogram.h"

namespace dc::volume {
namespace {

namespace fs = std::filesystem;

const fs::path kVolumes = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes";

struct Expected {
  const char* path;
  Dims dims;
  ScalarType type;
  glm::dvec3 spacing;
  double lo, hi;  // scaled value range
};

Volume load(const Expected& e, const LoadOptions& opts = {}) {
  auto v = openVolume((kVolumes / e.path).string(), opts);
  EXPECT_TRUE(v) << v.error().str();
  return v ? std::move(*v) : Volume{};
}

void check(const Expected& e, const Volume& v) {
  ASSERT_FALSE(v.empty()) << e.path;
  EXPECT_EQ(v.dims(), e.dims) << e.path;
  EXPECT_EQ(v.type(), e.type) << e.path;
  const auto s = v.spacing();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s[a], e.spacing[a], 2e-4 * e.spacing[a]) << e.path;
  const auto [lo, hi] = v.valueRange();
  EXPECT_NEAR(lo, e.lo, 1e-3 * std::max(1.0, std::abs(e.lo))) << e.path;
  EXPECT_NEAR(hi, e.hi, 1e-3 * std::max(1.0, std::abs(e.hi))) << e.path;
}

#define SKIP_WITHOUT_SHARED() \
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes

TEST(RealVolumes, NiftiFilesMatchTheReadme) {
  // NIfTI: dims, type, pixdim, scl_slope-scaled ranges as README §3.4–3.6 state them.
  SKIP_WITHOUT_SHARED();
  const Expected all[] = {
      {"CT_AVM.nii.gz", {256, 242, 154}, ScalarType::kU8, {0.7199, 0.7209, 1.0}, 0, 563.2},
      // README gives spm152's slope, not its range: its largest stored value is 250.
      {"spm152.nii.gz",
       {207, 256, 215},
       ScalarType::kU8,
       {0.7375, 0.7375, 0.7375},
       0,
       250 * 0.36296},
      {"spmMotor.nii.gz", {79, 95, 79}, ScalarType::kI16, {2, 2, 2}, -6.86, 12.16},
      {"spm12_OldNorm/PET.nii", {91, 109, 91}, ScalarType::kU8, {2, 2, 2}, 0, 1.0},
      {"spm12_OldNorm/T1.nii", {91, 109, 91}, ScalarType::kU8, {2, 2, 2}, 0, 255 * 0.0034295},
      {"spm12_OldNorm/Transm.nii", {91, 109, 91}, ScalarType::kU8, {2, 2, 2}, 0, 1.0},
  };
  for (const auto& e : all) {
    const Volume v = load(e);
    check(e, v);
  }
}

TEST(RealVolumes, PercentilesEqualNumpys) {
  // info's percentiles equal numpy.percentile (default method) of the scaled voxels, computed
  // once with numpy over the same files: CT_AVM is 95.9 % zeros, so its median is 0.
  SKIP_WITHOUT_SHARED();
  struct Case {
    const char* path;
    std::array<double, 7> want;  // p1 p5 p25 p50 p75 p95 p99
  };
  const Case cases[] = {
      {"CT_AVM.nii.gz", {0, 0, 0, 0, 0, 0, 205.402354}},
      {"spmMotor.nii.gz", {-1.580453189, -0.6054693907, 0, 0, 0, 1.726997558, 2.976149174}},
      {"spm12_OldNorm/T1.nii",
       {0.01028835098, 0.02743560262, 0.04115340393, 0.2572087746, 0.4664052445, 0.6618839132,
        0.7304729198}},
  };
  const double qs[] = {0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99};
  for (const Case& c : cases) {
    auto v = openVolume((kVolumes / c.path).string());
    ASSERT_TRUE(v) << c.path;
    const auto got = voxelPercentiles(*v, qs);
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(got[i], c.want[i], 1e-8 * (1 + std::abs(c.want[i]))) << c.path << " q=" << qs[i];
  }
}

TEST(RealVolumes, NiftiSformsGiveTheReadmeOrigins) {
  // srow translation columns and axis signs (spmMotor's x runs the other way from spm152's).
  SKIP_WITHOUT_SHARED();
  auto pet = openVolume((kVolumes / "spm12_OldNorm/PET.nii").string());
  auto motor = openVolume((kVolumes / "spmMotor.nii.gz").string());
  auto avg = openVolume((kVolumes / "spm152.nii.gz").string());
  ASSERT_TRUE(pet && motor && avg);
  EXPECT_EQ(glm::dvec3(pet->worldFromVoxel()[3]), glm::dvec3(90, -126, -72));
  EXPECT_EQ(pet->worldFromVoxel()[0][0], -2.0);
  EXPECT_EQ(glm::dvec3(motor->worldFromVoxel()[3]), glm::dvec3(78, -112, -70));
  EXPECT_LT(motor->worldFromVoxel()[0][0], 0.0);
  EXPECT_GT(avg->worldFromVoxel()[0][0], 0.0);
  EXPECT_NEAR(avg->worldFromVoxel()[3][0], -75.763, 1e-3);
}

TEST(RealVolumes, ToothDetachedNrrdIsBigEndianU16) {
  // tooth.nhdr: detached header, big-endian unsigned short, values 0…1300.
  SKIP_WITHOUT_SHARED();
  const Expected e{"tooth/tooth.nhdr", {103, 94, 161}, ScalarType::kU16, {1, 1, 1}, 0, 1300};
  check(e, load(e));
}

TEST(RealVolumes, VtkJsFoldersMatchTheirIndex) {
  // headsq (int16, rotated direction) and LIDC2 (uint8) HttpDataSet folders.
  SKIP_WITHOUT_SHARED();
  const Expected headsq{"headsq.vti", {64, 64, 93}, ScalarType::kI16, {3.2, 3.2, 1.5}, 0, 3926};
  const Expected lidc{"LIDC2.vti", {256, 256, 133}, ScalarType::kU8, {1.40625, 1.40625, 2.5}, 0,
                      255};
  const Volume h = load(headsq);
  check(headsq, h);
  check(lidc, load(lidc));
  // direction's first three entries are the i axis: (0.866, 0.5, 0) · 3.2.
  EXPECT_NEAR(h.worldFromVoxel()[0][0], 0.866 * 3.2, 1e-9);
  EXPECT_NEAR(h.worldFromVoxel()[0][1], 0.5 * 3.2, 1e-9);
  EXPECT_NEAR(h.worldFromVoxel()[1][0], -0.5 * 3.2, 1e-9);
}

TEST(RealVolumes, CtHeadFolderIsBigEndianInNumericOrder) {
  // CThead: 113 big-endian int16 slices in numeric order; aspect 1:1:2 from --spacing.
  // README §3.1 says 0…3139; the files hold 0…3272 (checked with an independent reader).
  SKIP_WITHOUT_SHARED();
  LoadOptions opts;
  opts.spacing = glm::dvec3(1, 1, 2);
  const Expected e{"CThead", {256, 256, 113}, ScalarType::kI16, {1, 1, 2}, 0, 3272};
  const Volume v = load(e, opts);
  check(e, v);
  // Numeric order: slice k of the volume is the file CThead.(k+1), not the k-th name in
  // lexicographic order (CThead.10 would come second).
  for (int k : {1, 9, 99}) {
    const auto path = kVolumes / "CThead" / ("CThead." + std::to_string(k + 1));
    FILE* f = std::fopen(path.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    unsigned char b[2];
    std::fseek(f, 2 * (128 * 256 + 128), SEEK_SET);
    ASSERT_EQ(std::fread(b, 1, 2, f), 2u);
    std::fclose(f);
    EXPECT_EQ(v.storedAt(128, 128, k), static_cast<std::int16_t>(b[0] << 8 | b[1])) << k;
  }
}

TEST(RealVolumes, CtHeadPatternReadsTheSameVolume) {
  // "CThead/CThead.%d" finds files 1..113 and gives the same voxels as the folder.
  SKIP_WITHOUT_SHARED();
  auto a = openVolume((kVolumes / "CThead").string());
  auto b = openVolume((kVolumes / "CThead/CThead.%d").string());
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->dims(), b->dims());
  EXPECT_TRUE(std::equal(a->bytes().begin(), a->bytes().end(), b->bytes().begin()));
}

}  // namespace
}  // namespace dc::volume
