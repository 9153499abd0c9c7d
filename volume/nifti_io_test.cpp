// NIfTI-1: endianness, scl_slope/scl_inter (0 means none), sform over qform over pixdim,
// .nii.gz, and malformed headers refused.
#include "volume/nifti_io.h"

#include <array>
#include <cstring>

#include <gtest/gtest.h>

#include "volume/test_files.h"
#include "volume/volume_io.h"

namespace dc::volume {
namespace {

using testing::freshDir;
using testing::gzipped;
using testing::writeFile;

struct NiftiSpec {
  std::int16_t dims[3] = {3, 2, 2};
  std::int16_t datatype = 4, bitpix = 16;
  float pixdim[4] = {1, 0.5f, 0.75f, 2};
  float slope = 0, inter = 0;
  std::int16_t qform = 0, sform = 0;
  float quat[6] = {0, 0, 0, 0, 0, 0};  // b, c, d, qoffset x, y, z
  float srow[12] = {};
  float voxOffset = 352;
  const char* magic = "n+1";
};

void put(std::string& h, std::size_t at, const void* p, std::size_t n) {
  std::memcpy(h.data() + at, p, n);
}

std::string niftiBytes(const NiftiSpec& s, int nvox) {
  std::string h(352, '\0');
  const std::int32_t size = 348;
  put(h, 0, &size, 4);
  const std::int16_t dim[8] = {3, s.dims[0], s.dims[1], s.dims[2], 1, 1, 1, 1};
  put(h, 40, dim, 16);
  put(h, 70, &s.datatype, 2);
  put(h, 72, &s.bitpix, 2);
  put(h, 76, s.pixdim, 16);
  put(h, 108, &s.voxOffset, 4);
  put(h, 112, &s.slope, 4);
  put(h, 116, &s.inter, 4);
  put(h, 252, &s.qform, 2);
  put(h, 254, &s.sform, 2);
  put(h, 256, s.quat, 24);
  put(h, 280, s.srow, 48);
  put(h, 344, s.magic, 4);
  for (int i = 0; i < nvox; ++i) {
    const std::int16_t v = static_cast<std::int16_t>(10 * i - 20);
    h.append(reinterpret_cast<const char*>(&v), 2);
  }
  return h;
}

Result<Volume> readBytes(const std::string& name, const std::string& bytes) {
  const auto dir = freshDir("nifti_" + name);
  writeFile(dir / name, bytes);
  return openVolume((dir / name).string());
}

TEST(Nifti, PixdimOnlyAndSlopeZeroMeansNoScaling) {
  // No qform/sform: spacing from pixdim; scl_slope 0 leaves the values as stored.
  auto v = readBytes("a.nii", niftiBytes({}, 12));
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.75, 2));
  EXPECT_EQ(v->valueAt(2, 1, 1), 90);
  EXPECT_EQ(v->scaling().slope, 1.0);
}

TEST(Nifti, SlopeInterceptAndGzip) {
  // scl_slope 2, scl_inter −1 apply to the values; .nii.gz inflates into the buffer.
  NiftiSpec s;
  s.slope = 2;
  s.inter = -1;
  auto v = readBytes("b.nii.gz", gzipped(niftiBytes(s, 12)));
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->valueAt(0, 0, 0), -41);
  EXPECT_EQ(v->valueAt(2, 1, 1), 179);
}

TEST(Nifti, LargeGzipReadsInPiecesExactly) {
  // A read of several MiB goes in pieces (for its progress line): every voxel lands where
  // one read would put it, and a stream cut short is still refused as before.
  NiftiSpec s;
  s.dims[0] = 256;
  s.dims[1] = 128;
  s.dims[2] = 81;  // 5.06 MiB of int16: not a whole number of pieces
  const int n = 256 * 128 * 81;
  const std::string bytes = niftiBytes(s, n);
  auto v = readBytes("big.nii.gz", gzipped(bytes));
  ASSERT_TRUE(v) << v.error().str();
  for (int i : {0, 1, (1 << 19) - 1, 1 << 19, n / 2, n - 1}) {
    const auto [x, y, z] = std::array{i % 256, (i / 256) % 128, i / (256 * 128)};
    EXPECT_EQ(v->valueAt(x, y, z), static_cast<std::int16_t>(10 * i - 20)) << i;
  }
  // Cut inside the gzip stream, so the shortfall shows inside the pieces' loop.
  const std::string packed = gzipped(bytes);
  auto cut = readBytes("cut.nii.gz", packed.substr(0, packed.size() / 2));
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().str().find("cut.nii.gz"), std::string::npos) << cut.error().str();
}

TEST(Nifti, QformQuaternionGivesRotation) {
  // Quaternion (0,0,√½) turns i onto +y and j onto −x; qfac −1 flips k.
  NiftiSpec s;
  s.qform = 1;
  s.pixdim[0] = -1;
  s.quat[2] = static_cast<float>(std::sqrt(0.5));
  s.quat[3] = 10;
  auto v = readBytes("q.nii", niftiBytes(s, 12));
  ASSERT_TRUE(v) << v.error().str();
  const auto& m = v->worldFromVoxel();
  EXPECT_NEAR(m[0][1], 0.5, 1e-6);
  EXPECT_NEAR(m[0][0], 0.0, 1e-6);
  EXPECT_NEAR(m[1][0], -0.75, 1e-6);
  EXPECT_NEAR(m[2][2], -2.0, 1e-6);
  EXPECT_EQ(m[3][0], 10.0);
}

TEST(Nifti, SformWinsOverQform) {
  // sform_code > 0: srow rows are used as they stand.
  NiftiSpec s;
  s.qform = 1;
  s.sform = 2;
  const float srow[12] = {-2, 0, 0, 90, 0, 2, 0, -126, 0, 0, 3, -72};
  std::memcpy(s.srow, srow, sizeof srow);
  auto v = readBytes("s.nii", niftiBytes(s, 12));
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->spacing(), glm::dvec3(2, 2, 3));
  EXPECT_EQ(glm::dvec3(v->worldFromVoxel()[3]), glm::dvec3(90, -126, -72));
}

TEST(Nifti, BigEndianHeaderAndData) {
  // A byte-swapped header is recognised by sizeof_hdr and its data swapped in place.
  std::string b = niftiBytes({}, 12);
  const auto swap = [&](std::size_t at, std::size_t n) {
    std::reverse(b.begin() + at, b.begin() + at + n);
  };
  swap(0, 4);
  for (int i = 0; i < 8; ++i) swap(40 + 2 * i, 2);
  swap(70, 2);
  swap(72, 2);
  for (int i = 0; i < 4; ++i) swap(76 + 4 * i, 4);
  swap(108, 4);
  for (int i = 0; i < 12; ++i) swap(352 + 2 * i, 2);
  auto v = readBytes("be.nii", b);
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->valueAt(2, 1, 1), 90);
  EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.75, 2));
}

TEST(Nifti, MalformedHeadersAreBadInput) {
  // Each broken field gives exit 2 and a message naming it.
  struct Case {
    const char* name;
    NiftiSpec spec;
    int nvox;
    const char* message;
  };
  std::vector<Case> cases;
  const auto add = [&](const char* n, auto edit, int nvox, const char* msg) {
    NiftiSpec s;
    edit(s);
    cases.push_back({n, s, nvox, msg});
  };
  add(
      "zero", [](NiftiSpec& s) { s.dims[1] = 0; }, 0, "dim[2] is 0");
  add(
      "neg", [](NiftiSpec& s) { s.dims[0] = -5; }, 0, "must be positive");
  add(
      "type", [](NiftiSpec& s) { s.datatype = 64; }, 12, "unsupported datatype 64");
  add(
      "magic", [](NiftiSpec& s) { s.magic = "xx1"; }, 12, "magic");
  add(
      "spacing", [](NiftiSpec& s) { s.pixdim[2] = 0; }, 12, "pixdim");
  add(
      "spacingnan", [](NiftiSpec& s) { s.pixdim[1] = NAN; }, 12, "pixdim");
  add(
      "offset", [](NiftiSpec& s) { s.voxOffset = 100; }, 12, "vox_offset");
  add(
      "short", [](NiftiSpec&) {}, 11, "truncated");
  add(
      "long", [](NiftiSpec&) {}, 13, "disagrees");
  add(
      "sform", [](NiftiSpec& s) { s.sform = 1; }, 12, "zero length");
  for (const auto& c : cases) {
    auto v = readBytes(std::string(c.name) + ".nii", niftiBytes(c.spec, c.nvox));
    ASSERT_FALSE(v) << c.name;
    EXPECT_EQ(v.error().exitStatus(), 2) << c.name;
    EXPECT_NE(v.error().message.find(c.message), std::string::npos)
        << c.name << ": " << v.error().str();
  }
  auto trunc = readBytes("h.nii", niftiBytes({}, 0).substr(0, 200));
  ASSERT_FALSE(trunc);
  EXPECT_NE(trunc.error().str().find("h.nii: "), std::string::npos);
}

}  // namespace
}  // namespace dc::volume
