// Issue 13 from the command line: data units in `info`, `--tf list` and the presets' names,
// radiographs of CT not in HU, --attenuation and --window, and their bad input.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/run_command.h"
#include "volume/image.h"
#include "volume/transfer_function.h"

namespace dc {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;
const std::string kExe = DEPTHCUE_EXE;
const fs::path kVolumes = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes";

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() / ("depthcue_units_" + name);
}

TEST(DataUnitsCli, InfoReportsTheUnitsInJsonAndOnStderr) {
  // info's JSON carries data_units (CThead: CT mapped to HU) and stderr one [units] line.
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes;
  auto r = runCommand(kExe + " info " + (kVolumes / "CThead").string() + " --spacing 1,1,2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["data_units"]["kind"], "ct-mapped");
  EXPECT_TRUE(j["data_units"].contains("hu_from_value"));
  EXPECT_NE(r.err.find("[units]"), std::string::npos);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  auto ph = runCommand(kExe + " info phantom:head:16");
  ASSERT_EQ(ph.status, 0);
  EXPECT_EQ(nlohmann::json::parse(ph.out)["data_units"]["kind"], "ct-hu");
}

TEST(DataUnitsCli, TfListAndUnknownPresetsNameEveryPreset) {
  // --tf list prints every preset with a line each (exit 0, no volume needed); an unknown
  // preset is a usage error that names them all; --help lists them too.
  auto list = runCommand(kExe + " render --tf list");
  ASSERT_EQ(list.status, 0) << list.err;
  auto bad = runCommand(kExe + " render phantom:head:16 --out " + tmp("x.png").string() +
                        " --tf no-such-preset");
  EXPECT_EQ(bad.status, 2);
  auto help = runCommand(kExe + " render --help");
  for (const auto& name : TransferFunction::presetNames()) {
    EXPECT_NE(list.out.find("  " + name + " "), std::string::npos) << name;
    EXPECT_NE(bad.err.find(name), std::string::npos) << name;
    EXPECT_NE(help.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(list.out.find("auto"), std::string::npos);
  auto none = runCommand(kExe + " render --tf auto");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("--out"), std::string::npos) << none.err;
}

TEST(DataUnitsCli, RadiographOfCtNotInHuIsNoWhiteRectangle) {
  // CThead (stored air ~25): the default radiograph has black air around a head whose pixels
  // spread over the display range; --attenuation hu gives the old all-white box.
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes;
  const std::string src = (kVolumes / "CThead").string();
  const auto out = tmp("cthead.png"), hu = tmp("cthead_hu.png");
  auto r = runCommand(kExe + " xray drr " + src + " --width-px 48 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("ct-mapped"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["window"].size(), 2u);
  auto img = readImage(out.string());
  ASSERT_TRUE(img);
  std::size_t white = 0, black = 0, mid = 0;
  for (float p : img->pixels) {
    white += p >= 0.99f;
    black += p <= 0.01f;
    mid += p > 0.05f && p < 0.95f;
  }
  const double n = static_cast<double>(img->pixels.size());
  EXPECT_LT(white / n, 0.05);
  EXPECT_GT(black / n, 0.1);
  EXPECT_GT(mid / (n - black), 0.4) << "of the pixels that are not black";
  auto h = runCommand(kExe + " xray drr " + src +
                      " --width-px 48 --attenuation hu --window none "
                      "--out " +
                      hu.string());
  ASSERT_EQ(h.status, 0) << h.err;
  auto himg = readImage(hu.string());
  ASSERT_TRUE(himg);
  std::size_t bright = 0;  // water everywhere: the whole box is all but white
  for (float p : himg->pixels) bright += p >= 0.85f;
  EXPECT_GT(static_cast<double>(bright) / static_cast<double>(himg->pixels.size()), 0.5);
  fs::remove(out);
  fs::remove(hu);
}

TEST(DataUnitsCli, BadAttenuationAndWindowAreUsageErrors) {
  // Absurd coefficients and windows: exit 2 with one line naming the option.
  for (const std::string opts :
       {"--attenuation auto:0", "--attenuation hu:1e9", "--attenuation linear:nan", "--window 1,0",
        "--window 0,nan", "--window wide"}) {
    auto r = runCommand(kExe + " xray drr phantom:head:16 --width-px 16 --out " +
                        tmp("bad.png").string() + " " + opts);
    EXPECT_EQ(r.status, 2) << opts;
    const std::string option = opts.substr(0, opts.find(' '));
    EXPECT_NE(r.err.find(option), std::string::npos) << opts << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << opts << ": " << r.err;
  }
}

TEST(DataUnitsCli, DegenerateRadiographIsWarnedAbout) {
  // A tiny linear coefficient leaves every ray all but unattenuated: the object's pixels span
  // less than 1e-3 and a warning says so (the file is still written).
  auto r = runCommand(kExe +
                      " xray drr phantom:head:16 --width-px 16 --attenuation linear:1e-9 "
                      "--out " +
                      tmp("flat.png").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  fs::remove(tmp("flat.png"));
}

}  // namespace
}  // namespace dc
