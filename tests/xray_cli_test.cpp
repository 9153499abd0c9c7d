// depthcue xray ... and bench drr driven as a user would: JSON out, exit statuses, errors.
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

const std::string kExe = DEPTHCUE_EXE;
const std::string kStatscan =
    std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/geometry/statscan.json";

std::filesystem::path tempDir(const char* name) {
  auto d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

TEST(XrayCli, ProjectPrintsPixelsAsJson) {
  // The hand-computed θ = 0 case through the command: r_x = L_s·x/z in pixels.
  auto r =
      runCommand(kExe + " xray project --geometry " + kStatscan + " --theta 0 --point 13,6,650");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["r_px"][0].get<double>(), (1300.0 / 0.06) * 13 / 650, 1e-9);
  EXPECT_NEAR(j["r_px"][1].get<double>(), 100.0, 1e-9);
  EXPECT_TRUE(j["in_image"].get<bool>());
}

TEST(XrayCli, ProjectThenTriangulateRoundTrips) {
  // Two `project` outputs fed to `triangulate` give back the point (default geometry).
  auto pixelAt = [](double theta) {
    auto r =
        runCommand(kExe + " xray project --theta " + std::to_string(theta) + " --point -20,35,790");
    EXPECT_EQ(r.status, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    char buf[128];
    std::snprintf(buf, sizeof buf, "%g:%.17g,%.17g", theta, j["pixel"][0].get<double>(),
                  j["pixel"][1].get<double>());
    return std::string(buf);
  };
  auto r = runCommand(kExe + " xray triangulate --view " + pixelAt(10) + " --view " + pixelAt(25));
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["point_mm"][0].get<double>(), -20, 1e-7);
  EXPECT_NEAR(j["point_mm"][1].get<double>(), 35, 1e-7);
  EXPECT_NEAR(j["point_mm"][2].get<double>(), 790, 1e-7);
  EXPECT_GT(j["condition_number"].get<double>(), 1);
}

TEST(XrayCli, RefusalsExitTwoWithOneLine) {
  // Behind the source, a singular pair, a malformed view: exit 2, "depthcue: ..." on stderr.
  auto behind = runCommand(kExe + " xray project --theta 0 --point 0,0,-5");
  EXPECT_EQ(behind.status, 2);
  EXPECT_NE(behind.err.find("behind the X-ray source"), std::string::npos);
  auto same = runCommand(kExe + " xray triangulate --view 30:100,50 --view 30:120,50");
  EXPECT_EQ(same.status, 2);
  EXPECT_NE(same.err.find("singular pair"), std::string::npos);
  auto bad = runCommand(kExe + " xray triangulate --view 30:100 --view 31:120,50");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("THETA:U,V"), std::string::npos);
}

TEST(XrayCli, MalformedGeometryFilesAreNamed) {
  // Unknown keys, wrong types, negative distances, broken JSON: exit 2 naming the file.
  const auto dir = tempDir("depthcue_xray_geometry");
  const char* cases[] = {R"({"source_to_detector_mm": 1300, "colour": "blue"})",
                         R"({"source_to_detector_mm": "1300"})",
                         R"({"source_to_detector_mm": -1300})", R"({"pixel_pitch_mm": 0.06,)"};
  char name[32];
  int i = 0;
  for (const char* text : cases) {
    std::snprintf(name, sizeof name, "g%d.json", i++);
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    for (const std::string cmd : {" xray project --theta 0 --point 0,0,500 --geometry ",
                                  " xray drr phantom:head:16 --out x.png --geometry "}) {
      auto r = runCommand(kExe + cmd + path);
      EXPECT_EQ(r.status, 2) << text;
      EXPECT_NE(r.err.find("depthcue: " + path + ": "), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  }
  auto missing = runCommand(kExe + " xray project --theta 0 --point 0,0,500 --geometry " +
                            (dir / "none.json").string());
  EXPECT_EQ(missing.status, 2);
}

TEST(XrayCli, PlanFindsAnAngleOrSaysWhyNot) {
  // A reachable budget gives met = true; an impossible one exits 2 with the reason.
  auto ok = runCommand(kExe + " xray plan --theta 0 --volume phantom:head:32 --parallax-px 40");
  ASSERT_EQ(ok.status, 0) << ok.err;
  auto j = nlohmann::json::parse(ok.out);
  EXPECT_TRUE(j["met"].get<bool>());
  EXPECT_NEAR(j["max_parallax_px"].get<double>(), 40, 1e-6);
  auto no = runCommand(kExe +
                       " xray plan --theta 0 --region -10,-10,790,10,10,810 "
                       "--parallax-px 1e6");
  EXPECT_EQ(no.status, 2);
  EXPECT_NE(no.err.find("no gantry angle within [0, 90]"), std::string::npos);
  EXPECT_FALSE(nlohmann::json::parse(no.out)["met"].get<bool>());
}

TEST(XrayCli, DrrWritesSixteenBitFramesOfASequence) {
  // A sequence writes one 16-bit file per angle; the images differ as the gantry turns.
  const auto dir = tempDir("depthcue_xray_drr");
  auto r = runCommand(kExe + " xray drr phantom:head:24 --width-px 48 --sequence 0:90:45 --out " +
                      (dir / "f.png").string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["frames"].size(), 3u);
  EXPECT_EQ(j["scanner_from_world_offset_mm"].size(), 3u);
  auto a = readImage((dir / "f_000.png").string());
  auto b = readImage((dir / "f_002.png").string());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->width, 48);
  EXPECT_NE(a->pixels, b->pixels);
  auto exr = runCommand(kExe +
                        " xray drr phantom:head:16 --width-px 32 --mode line-integral "
                        "--out " +
                        (dir / "li.exr").string());
  ASSERT_EQ(exr.status, 0) << exr.err;
  auto f = readImage((dir / "li.exr").string());
  ASSERT_TRUE(f);
  float mx = 0;
  for (float p : f->pixels) mx = std::max(mx, p);
  EXPECT_NEAR(mx,
              0.25 * nlohmann::json::parse(exr.out)["frames"][0]["max_line_integral"].get<double>(),
              1e-6);
}

TEST(XrayCli, DrrRefusesBadOptions) {
  // A zero step, a backward sequence, an unknown mode: usage errors, exit 2.
  for (const std::string opts : {"--step 0", "--sequence 0:10:-1", "--mode negative",
                                 "--attenuation density", "--binning 0"}) {
    auto r = runCommand(kExe + " xray drr phantom:head:16 --out /tmp/never.png " + opts);
    EXPECT_EQ(r.status, 2) << opts;
    EXPECT_NE(r.err.find("depthcue:"), std::string::npos) << opts;
  }
}

TEST(XrayCli, BenchDrrPrintsErrorAgainstTime) {
  // bench drr: finer steps have smaller error; JSON has one row per step.
  auto r = runCommand(kExe + " bench drr --size 24 --width-px 32 --repeats 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 5u);
  EXPECT_LT(j["rows"][4]["rmse"].get<double>(), j["rows"][0]["rmse"].get<double>());
  auto table = runCommand(kExe + " bench drr --size 16 --width-px 16 --repeats 1");
  ASSERT_EQ(table.status, 0);
  EXPECT_NE(table.out.find("median_ms"), std::string::npos);
}

TEST(XrayCli, PrepareCropsAlignsAndPairsASequence) {
  // DRR frames → prepare: markers follow the crop, pairs are N apart, files are written.
  const auto dir = tempDir("depthcue_xray_prepare");
  auto drr = runCommand(kExe + " xray drr phantom:head:16 --width-px 32 --sequence 0:30:10 --out " +
                        (dir / "in" / "f.png").string());
  ASSERT_EQ(drr.status, 0) << drr.err;
  std::ofstream(dir / "m.json")
      << R"({"markers": {"c": [[16, 6], [17, 6], [18, 6], [19, 6]], "d": [[10, 5], [11, 5], [12, 5], [13, 5]]}})";
  auto r = runCommand(kExe + " xray prepare " + (dir / "in").string() + " --out " +
                      (dir / "out").string() + " --markers " + (dir / "m.json").string() +
                      " --crop 2,1,28,10 --median 1 --align translation --pairs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["frames"].size(), 4u);
  ASSERT_EQ(j["pairs"].size(), 2u);
  EXPECT_EQ(j["pairs"][1][1].get<int>(), 3);
  EXPECT_DOUBLE_EQ(j["markers"]["c"][0][0].get<double>(), 14.0);
  // Both markers move alike, so translation alignment brings them onto frame 0's exactly.
  EXPECT_NEAR(j["markers"]["d"][3][0].get<double>(), j["markers"]["d"][0][0].get<double>(), 1e-9);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "frame_003.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "sequence.json"));
  std::ofstream(dir / "bad.json") << R"({"markers": {"c": [1]}})";
  auto bad = runCommand(kExe + " xray prepare " + (dir / "in").string() + " --out " +
                        (dir / "out2").string() + " --markers " + (dir / "bad.json").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find((dir / "bad.json").string()), std::string::npos);
}

}  // namespace
}  // namespace dc
