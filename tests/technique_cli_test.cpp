// depthcue render --technique region|dual and bench twostage (seed 000) driven as a user would.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/run_command.h"
#include "volume/image.h"

namespace dc {
using namespace dc::volume;
namespace {

std::string exe() {
  return std::string(DEPTHCUE_EXE);
}
std::filesystem::path tmp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("depthcue_technique_" + name);
}
std::string spm(const std::string& name) {
  return std::string(DEPTHCUE_SHARED_DIR) + "/data/volumes/" + name;
}

double pixelSum(const Image& im, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s += im.at(x, y, 0) + im.at(x, y, 1) + im.at(x, y, 2);
  return s;
}

// Region enhancement changes the image around the region's projection and not the corners;
// the two-stage path gives the same picture as one pass (to 8-bit rounding).
TEST(TechniqueCli, RegionRendersAndTwoStageMatchesOnePass) {
  const auto plain = tmp("plain.png"), region = tmp("region.png"), two = tmp("two.png");
  const std::string common =
      " render phantom:head:40 --width 48 --height 48 --azimuth 0 "
      "--elevation 0 --step 1 ";
  ASSERT_EQ(runCommand(exe() + common + "--out " + plain.string()).status, 0);
  auto r =
      runCommand(exe() + common + "--technique region --r0 0.3 --a0 0.3 --out " + region.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("region r0 0.3"), std::string::npos) << r.err;
  r = runCommand(exe() + common + "--technique region --r0 0.3 --a0 0.3 --partial-storage 4 " +
                 "--out " + two.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("two-stage n 4"), std::string::npos) << r.err;
  const auto a = readImage(plain.string()), b = readImage(region.string()),
             c = readImage(two.string());
  ASSERT_TRUE(a && b && c);
  EXPECT_GT(std::abs(pixelSum(*b, 18, 18, 30, 30) - pixelSum(*a, 18, 18, 30, 30)), 1.0);
  EXPECT_NEAR(pixelSum(*b, 0, 0, 4, 4), pixelSum(*a, 0, 0, 4, 4), 0.05);
  double worst = 0;
  for (std::size_t i = 0; i < b->pixels.size(); ++i)
    worst = std::max(worst, static_cast<double>(std::abs(b->pixels[i] - c->pixels[i])));
  EXPECT_LE(worst, 1.5 / 255.0);  // one pass stops early at 0.99, two-stage runs rays out
  r = runCommand(exe() + common + "--technique region --stereo anaglyph-dubois --out " +
                 two.string());
  EXPECT_EQ(r.status, 0) << r.err;
}

// Bad technique options exit 2 with one line naming the option or the file.
TEST(TechniqueCli, BadOptionsExitTwoNamingThem) {
  const auto out = tmp("bad.png");
  const std::string base =
      exe() + " render phantom:head:16 --width 8 --height 8 --out " + out.string() + " ";
  struct Case {
    std::string opts, mentions;
  };
  for (const Case& c : std::vector<Case>{
           {"--technique blur", "--technique"},
           {"--technique region --r0 -1", "--r0"},
           {"--technique region --l 0.8 --h 0.2", "--l"},
           {"--technique region --roi 0.5,0.5", "--roi"},
           {"--technique region --partial-storage -3", "--partial-storage"},
           {"--technique dual", "--second"},
           {"--technique region --second phantom:head:8", "--second"},
           {"--technique dual --second /nonexistent/pet.nii", "/nonexistent/pet.nii"},
           {"--technique dual --second phantom:head:8 --stereo anaglyph-dubois", "--stereo"},
           {"--technique region --partial-storage 4 --stereo anaglyph-dubois", "--partial-storage"},
       }) {
    auto r = runCommand(base + c.opts);
    EXPECT_EQ(r.status, 2) << c.opts << ": " << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << c.opts << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.opts << ": " << r.err;
  }
}

// Real data: SPM's PET over its T1 on one grid, and spmMotor's fMRI over spm152 (different
// grids, resampled); a second volume elsewhere in the world is refused naming it.
TEST(TechniqueCli, DualModalityOnRealData) {
  if (!std::filesystem::exists(spm("spm12_OldNorm/PET.nii")))
    GTEST_SKIP() << "shared data absent: " << spm("spm12_OldNorm");
  const auto out = tmp("dual.png");
  auto r = runCommand(exe() + " render " + spm("spm12_OldNorm/T1.nii") + " --second " +
                      spm("spm12_OldNorm/PET.nii") +
                      " --technique dual --width 64 --height 64 --r0 0.3 --a0 0.3 --l 0.05 "
                      "--h 0.9 --out " +
                      out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("one grid"), std::string::npos) << r.err;
  r = runCommand(exe() + " render " + spm("spm152.nii.gz") + " --second " + spm("spmMotor.nii.gz") +
                 " --technique dual --width 64 --height 64 --partial-storage 8 --out " +
                 out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("resampled grid"), std::string::npos) << r.err;
  const auto far = tmp("far.nrrd");  // a 4³ volume 5 m away from the head
  {
    std::ofstream f(far, std::ios::binary);
    f << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nspace: left-posterior-superior\n"
         "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (5000,5000,5000)\n"
         "encoding: raw\n\n"
      << std::string(64, '\x40');
  }
  r = runCommand(exe() + " render " + spm("spm152.nii.gz") + " --second " + far.string() +
                 " --technique dual --width 16 --height 16 --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(far.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
}

// bench twostage at a small size: Table 1's nine cells, storage falling with n, and the
// supplemental update agreeing with the single pass.
TEST(TechniqueCli, BenchTwoStageSmall) {
  auto r = runCommand(exe() + " bench twostage --size 64 --frames 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["table1"].size(), 9u);
  for (const auto& c : j["table1"]) EXPECT_GT(c["percent"].get<double>(), 0.0);
  ASSERT_EQ(j["updates"].size(), 3u);
  EXPECT_GT(j["updates"][0]["storage_mib"].get<double>(),
            j["updates"][2]["storage_mib"].get<double>());
  for (const auto& u : j["updates"]) {
    ASSERT_TRUE(u["timed"].get<bool>());
    EXPECT_LT(u["max_error"].get<double>(), 1e-5);
  }
  EXPECT_FALSE(j.contains("viewer"));  // the viewer row only when asked for
  // The viewer row: cursor moves over rocking frames, each redrawn to single-pass accuracy.
  r = runCommand(exe() +
                 " bench twostage --size 16 --frames 1 --json --viewer-frames 2 "
                 "--viewer-volume 32 --viewer-eye 96 --viewer-moves 4");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto v = nlohmann::json::parse(r.out)["viewer"];
  EXPECT_EQ(v["frames"].get<int>(), 2);
  EXPECT_GT(v["updates"].get<int>(), 0);
  EXPECT_GT(v["updates_per_s"].get<double>(), 0.0);
  EXPECT_LT(v["max_error"].get<double>(), 1e-4);  // 6.5e-6 measured; the cursor is drawn in
  r = runCommand(exe() + " bench twostage --size 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
}

// bench twostage --live: the region's live row beside the synchronous viewer row, exact at
// rest, its coarse updates compared with the exact ones of the same point.
TEST(TechniqueCli, BenchTwoStageLiveRow) {
  auto r = runCommand(exe() +
                      " bench twostage --size 16 --frames 1 --json --viewer-frames 3 "
                      "--viewer-volume 32 --viewer-eye 48 --viewer-moves 4 --live");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("viewer"));
  ASSERT_TRUE(j.contains("live")) << r.out;
  const auto& live = j["live"];
  EXPECT_EQ(live["frames"], 3);
  EXPECT_GT(live["updates_per_s"].get<double>(), 0.0);
  EXPECT_GT(live["exact_updates"].get<long long>(), 0);
  EXPECT_LT(live["rest_max_error"].get<double>(), 1e-4);
  EXPECT_NE(live["how"].get<std::string>().find("region follows the cursor"), std::string::npos);
}

}  // namespace
}  // namespace dc
