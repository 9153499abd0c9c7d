// The depthcue executable driven as a user would: exit statuses and error lines.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/run_command.h"

namespace dc {
namespace {

TEST(Cli, UnknownCommandIsUsageError) {
  // A wrong subcommand exits 2 with one line on stderr.
  auto r = runCommand(std::string(DEPTHCUE_EXE) + " no-such-command");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("depthcue:"), std::string::npos);
}

TEST(Cli, InfoOnMissingFileNamesIt) {
  // The error names the file and says what is wrong.
  auto r = runCommand(std::string(DEPTHCUE_EXE) + " info /nonexistent/volume.nrrd");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/volume.nrrd: file does not exist"), std::string::npos);
}

TEST(Cli, DemoWritesItsOutputs) {
  // The main job runs headless and leaves its files behind.
  const auto dir = std::filesystem::temp_directory_path() / "depthcue_cli_demo";
  std::filesystem::remove_all(dir);
  auto r = runCommand(std::string(DEPTHCUE_EXE) + " demo --size 32 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "phantom_info.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "phantom_slices.png"));
}

}  // namespace
}  // namespace dc
