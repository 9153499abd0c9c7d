// depthcue render --technique visibility and bench visibility (seed 003) driven as a user would.
#include <algorithm>
#include <filesystem>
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
  return std::filesystem::temp_directory_path() / ("depthcue_visibility_" + name);
}
std::string shared(const std::string& name) {
  return std::string(DEPTHCUE_SHARED_DIR) + "/data/volumes/" + name;
}

double pixelDiff(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) s += std::abs(a.at(x, y, c) - b.at(x, y, c));
  return s;
}

// The phantom's PET tumour behind the skull: the technique reports its visibility rising to the
// requested level, changes the picture where the tumour projects and leaves the corners alone.
TEST(VisibilityCli, PhantomTumourReachesTheRequestedVisibility) {
  const auto plain = tmp("plain.png"), vis = tmp("vis.png");
  const std::string common =
      " render phantom:head:40 --tf phantom --width 48 --height 48 --azimuth 0 --elevation 0 ";
  ASSERT_EQ(runCommand(exe() + common + "--out " + plain.string()).status, 0);
  auto r = runCommand(exe() + common +
                      "--technique visibility --functional phantom:tumour --window 500,2000 "
                      "--visibility 0.6 --out " +
                      vis.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("requested 0.600 reached"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("context kept"), std::string::npos) << r.err;
  const auto a = readImage(plain.string()), b = readImage(vis.string());
  ASSERT_TRUE(a && b);
  EXPECT_GT(pixelDiff(*a, *b, 0, 0, 48, 48), 1.0);
  EXPECT_EQ(pixelDiff(*a, *b, 0, 0, 4, 4), 0.0);
  // The geometric ROI (no functional volume) and per-ray histograms.
  r = runCommand(exe() + common +
                 "--technique visibility --roi 0.6,0.36,0.62 --roi-radii 0.08,0.08,0.08 "
                 "--histogram ray --iterations 2 --visibility 1 --out " +
                 vis.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("not reached after 2 iterations"), std::string::npos) << r.err;
}

// Bad visibility options exit 2 with one line naming the option or the file.
TEST(VisibilityCli, BadOptionsExitTwoNamingThem) {
  const auto out = tmp("bad.png");
  const std::string base =
      exe() + " render phantom:head:16 --width 8 --height 8 --out " + out.string() + " ";
  const std::string tumour = "--technique visibility --functional phantom:tumour ";
  struct Case {
    std::string opts, mentions;
  };
  for (const Case& c : std::vector<Case>{
           {"--technique visibility --window 1,2", "--functional"},
           {"--technique visibility --functional phantom:tumour", "--window"},
           {tumour + "--window 5000,6000", "--window 5000,6000"},
           {tumour + "--window 3,2", "--window"},
           {tumour + "--window 500,2000 --visibility 1.5", "--visibility"},
           {tumour + "--window 500,2000 --iterations 11", "--iterations"},
           {tumour + "--window 500,2000 --exponent -1", "--exponent"},
           {tumour + "--window 500,2000 --bins 12", "--bins"},
           {tumour + "--window 500,2000 --histogram pixel", "--histogram"},
           {tumour + "--window 500,2000 --stereo anaglyph-dubois", "--stereo"},
           {tumour + "--window 500,2000 --mode mip", "--mode dvr"},
           {"--technique visibility --functional /nonexistent/pet.nii --window 1,2",
            "/nonexistent/pet.nii"},
           {"--technique region --window 1,2", "--technique visibility"},
           {"--technique visibility --roi-radii 0.1,0.1,0.1 --functional phantom:tumour",
            "--roi-radii"},
       }) {
    auto r = runCommand(base + c.opts);
    EXPECT_EQ(r.status, 2) << c.opts << ": " << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << c.opts << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.opts << ": " << r.err;
  }
}

// Real data: SPM's PET template over its T1 (one grid), the ROI from the PET's brightest band.
TEST(VisibilityCli, SpmPetOverT1) {
  if (!std::filesystem::exists(shared("spm12_OldNorm/PET.nii")))
    GTEST_SKIP() << "shared data absent: " << shared("spm12_OldNorm");
  const auto out = tmp("spm.png");
  auto r = runCommand(exe() + " render " + shared("spm12_OldNorm/T1.nii") + " --functional " +
                      shared("spm12_OldNorm/PET.nii") +
                      " --technique visibility --window 0.8,1,0.05 --width 64 --height 64 --out " +
                      out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("one grid"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("final visibility"), std::string::npos) << r.err;
}

// bench visibility at a small size: plain and 1-3 iterations at both steps, the ROI's
// visibility not falling with more iterations, errors against the fine reference reported.
TEST(VisibilityCli, BenchVisibilitySmall) {
  auto r = runCommand(exe() + " bench visibility --size 16 --frames 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 8u);
  EXPECT_GT(j["roi_rays"].get<int>(), 0);
  for (int s = 0; s < 2; ++s) {
    const auto& rows = j["rows"];
    EXPECT_EQ(rows[s * 4]["iterations"].get<int>(), 0);
    for (int n = 1; n <= 3; ++n) {
      EXPECT_GT(rows[s * 4 + n]["ratio"].get<double>(), 1.0);
      EXPECT_GE(rows[s * 4 + n]["visibility"].get<double>(),
                rows[s * 4 + n - 1]["visibility"].get<double>());
      EXPECT_GE(rows[s * 4 + n]["rmse"].get<double>(), 0.0);
    }
  }
  r = runCommand(exe() + " bench visibility --size 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dc
