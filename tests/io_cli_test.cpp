// `depthcue info` as a user runs it: every real volume is read with the right dims, type and
// spacing; every malformed input gives exit 2 and exactly one stderr line naming the file.
#include <filesystem>
#include <string>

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

}  // namespace
}  // namespace dc
