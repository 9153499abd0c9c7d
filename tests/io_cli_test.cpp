// `depthcue info` as a user runs it: every real volume is read with the right dims, type and
// spacing; every malformed input gives exit 2 and exactly one stderr line naming the file.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/run_command.h"

namespace dc {
namespace {

namespace fs = std::filesystem;

const fs::path kVolumes = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes";
const fs::path kBad = fs::path(DEPTHCUE_SOURCE_DIR) / "tests" / "data" / "bad";

CommandResult info(const std::string& source, const std::string& extra = {}) {
  return runCommand(std::string(DEPTHCUE_EXE) + " info '" + source + "'" + extra);
}

TEST(IoCli, InfoReadsEveryRealVolume) {
  // dims, scalar type and spacing of each volume in ../shared/data/volumes (README §3).
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes;
  struct Row {
    const char* path;
    std::array<int, 3> dims;
    const char* type;
    std::array<double, 3> spacing;
    const char* extra;
  };
  const Row rows[] = {
      {"CThead", {256, 256, 113}, "i16", {1, 1, 2}, " --spacing 1,1,2"},
      {"tooth/tooth.nhdr", {103, 94, 161}, "u16", {1, 1, 1}, ""},
      {"headsq.vti", {64, 64, 93}, "i16", {3.2, 3.2, 1.5}, ""},
      {"LIDC2.vti", {256, 256, 133}, "u8", {1.40625, 1.40625, 2.5}, ""},
      {"CT_AVM.nii.gz", {256, 242, 154}, "u8", {0.7199, 0.7209, 1.0}, ""},
      {"spm152.nii.gz", {207, 256, 215}, "u8", {0.7375, 0.7375, 0.7375}, ""},
      {"spmMotor.nii.gz", {79, 95, 79}, "i16", {2, 2, 2}, ""},
      {"spm12_OldNorm/PET.nii", {91, 109, 91}, "u8", {2, 2, 2}, ""},
      {"spm12_OldNorm/T1.nii", {91, 109, 91}, "u8", {2, 2, 2}, ""},
      {"spm12_OldNorm/Transm.nii", {91, 109, 91}, "u8", {2, 2, 2}, ""},
  };
  for (const auto& row : rows) {
    auto r = info((kVolumes / row.path).string(), row.extra);
    ASSERT_EQ(r.status, 0) << row.path << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << row.path;
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(j["dims"][a].get<int>(), row.dims[a]) << row.path;
      EXPECT_NEAR(j["spacing"][a].get<double>(), row.spacing[a], 2e-4 * row.spacing[a]) << row.path;
    }
    EXPECT_EQ(j["scalar_type"], row.type) << row.path;
    EXPECT_TRUE(j.contains("histogram") && j.contains("world_bounds")) << row.path;
  }
}

TEST(IoCli, EveryBadInputFailsWithOneLineNamingTheFile) {
  // tests/data/bad: truncated, oversized, overflowing, zero/negative dims, unknown types and
  // encodings, missing data, corrupt gzip, non-numeric fields, absurd spacing → exit 2.
  ASSERT_TRUE(fs::is_directory(kBad));
  int tried = 0;
  for (const auto& e : fs::directory_iterator(kBad)) {
    const std::string name = e.path().filename().string();
    if (name == "README.md" || name.ends_with(".json")) continue;
    auto r = info(e.path().string());
    ++tried;
    EXPECT_EQ(r.status, 2) << name << ": " << r.err;
    ASSERT_FALSE(r.err.empty()) << name;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << name << ": not one line: " << r.err;
    EXPECT_TRUE(r.err.starts_with("depthcue: ")) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << name;
  }
  EXPECT_GE(tried, 30);
}

TEST(IoCli, HeaderErrorsGiveTheLine) {
  // A bad header field is reported as FILE:LINE.
  auto r = info((kBad / "nrrd_non_numeric.nrrd").string());
  EXPECT_NE(r.err.find("nrrd_non_numeric.nrrd:4: "), std::string::npos) << r.err;
}

TEST(IoCli, BadSpacingOptionIsUsageError) {
  // --spacing 1,0,1 is refused before anything is read.
  auto r = info("phantom:head:8", " --spacing 1,0,1");
  EXPECT_EQ(r.status, 2) << r.err;
}

// A 4×4×4 float NRRD whose voxel n is values[n % values.size()].
fs::path floatNrrd(const std::string& name, const std::vector<float>& values) {
  const fs::path p = fs::temp_directory_path() / ("depthcue_io_" + name + ".nrrd");
  std::ofstream f(p, std::ios::binary);
  f << "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nendian: little\nencoding: raw\n\n";
  for (int n = 0; n < 64; ++n)
    f.write(reinterpret_cast<const char*>(&values[n % values.size()]), 4);
  return p;
}

TEST(IoCli, InfoCountsNonFiniteVoxels) {
  // NaN and ±inf voxels are counted and left out of the range and histogram (README, "Volumes").
  const fs::path p =
      floatNrrd("some_nan", {1.0f, NAN, 3.0f, INFINITY, 2.0f, -INFINITY, 2.5f, 1.5f});
  auto r = info(p.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["non_finite_voxels"], 24);
  EXPECT_EQ(j["value_range"], nlohmann::json({1.0, 3.0}));
  EXPECT_EQ(j["histogram"]["counts"].get<std::vector<int>>().size(), 64u);
  EXPECT_NE(r.err.find("24 of 64 voxels are NaN or infinite"), std::string::npos) << r.err;
  fs::remove(p);
}

TEST(IoCli, AllNaNVolumeIsReportedAndRefusedByRenderers) {
  // info says there is no finite voxel (exit 0, no ±3.4e38 range); render and drr refuse it
  // with one line naming the file.
  const fs::path p = floatNrrd("all_nan", {NAN});
  auto r = info(p.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["non_finite_voxels"], 64);
  EXPECT_TRUE(j["value_range"].is_null());
  EXPECT_TRUE(j["histogram"]["lo"].is_null());
  EXPECT_NE(r.err.find("no finite voxel"), std::string::npos) << r.err;
  const std::string out = (fs::temp_directory_path() / "depthcue_io_all_nan.png").string();
  for (const std::string& cmd : {" render '" + p.string() + "' --out " + out,
                                 " xray drr '" + p.string() + "' --out " + out}) {
    auto c = runCommand(std::string(DEPTHCUE_EXE) + cmd);
    EXPECT_EQ(c.status, 2) << cmd << ": " << c.err;
    EXPECT_EQ(c.err.find('\n'), c.err.size() - 1) << c.err;
    EXPECT_NE(c.err.find(p.filename().string() + ": no finite voxel"), std::string::npos) << c.err;
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove(p);
}

TEST(IoCli, VolumeWithNaNRendersInEveryMode) {
  // A float volume with NaN/inf voxels renders in every mode (no signal), shaded too.
  const fs::path p = floatNrrd("render_nan", {100.0f, NAN, 300.0f, INFINITY, 200.0f, -INFINITY});
  const std::string out = (fs::temp_directory_path() / "depthcue_io_render_nan.png").string();
  for (const char* mode : {"dvr", "mip", "minip", "additive"}) {
    auto c = runCommand(std::string(DEPTHCUE_EXE) + " render '" + p.string() + "' --out " + out +
                        " --width 32 --height 32 --shading --mode " + mode);
    EXPECT_EQ(c.status, 0) << mode << ": " << c.err;
  }
  auto d = runCommand(std::string(DEPTHCUE_EXE) + " xray drr '" + p.string() + "' --out " + out +
                      " --width-px 32");
  EXPECT_EQ(d.status, 0) << d.err;
  fs::remove(out);
  fs::remove(p);
}

}  // namespace
}  // namespace dc
