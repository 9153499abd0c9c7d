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

// The libraries a command loads, as the dynamic loader reports them (LD_DEBUG=files).
std::string loadedLibraries(const std::string& args) {
  const auto r = runCommand("LD_DEBUG=files " + std::string(DEPTHCUE_EXE) + " " + args);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  return r.err;
}

TEST(Cli, CommandsLoadOpenImageIoAndOsMesaOnlyWhereTheyUseThem) {
  // Statistics and PNG output start without OpenImageIO (~260 libraries) or OSMesa (LLVM);
  // a TIFF output loads the image module, and so OpenImageIO, on demand.
  const auto dir = std::filesystem::temp_directory_path() / "depthcue_cli_startup";
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "xy.csv").string();
  std::FILE* f = std::fopen(csv.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("x,y\n1,2\n2,3\n3,5\n4,4\n5,6\n", f);
  std::fclose(f);
  for (const std::string& args :
       {"stats pearson --csv " + csv + " --x x --y y",
        "render phantom:head:16 --width 32 --height 32 --out " + (dir / "a.png").string()}) {
    const std::string loaded = loadedLibraries(args);
    EXPECT_EQ(loaded.find("libOpenImageIO"), std::string::npos) << args;
    EXPECT_EQ(loaded.find("libOSMesa"), std::string::npos) << args;
  }
  const std::string tiff = loadedLibraries("render phantom:head:16 --width 32 --height 32 --out " +
                                           (dir / "a.tif").string());
  EXPECT_NE(tiff.find("dc_image_oiio"), std::string::npos);
  EXPECT_NE(tiff.find("libOpenImageIO"), std::string::npos);
}

}  // namespace
}  // namespace dc
