// `depthcue view --technique dual|visibility` and protocols with a data set's second volume,
// driven as a user would: the viewer renders both techniques in every output mode, the study
// checks and runs the real-data protocols and stores each trial's parameters.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_command.h"
#include "volume/image.h"

namespace dc {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

const std::string kExe = DEPTHCUE_EXE;
const std::string kView = kExe + " view phantom:head:40 --size 48 --headless --quit-after 2 ";
const fs::path kProtocols = fs::path(DEPTHCUE_SOURCE_DIR) / "tests/data/protocols";

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("depthcue_two_volume_" + std::to_string(getpid()) + name);
}

bool haveSpm() {
  return fs::exists(fs::path(DEPTHCUE_SHARED_DIR) / "data/volumes/spm12_OldNorm/PET.nii") &&
         fs::exists(fs::path(DEPTHCUE_SHARED_DIR) / "data/volumes/spmMotor.nii.gz");
}

double diffSum(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    s += std::abs(a.pixels[i] - b.pixels[i]);
  return s;
}

TEST(TwoVolumeCli, ViewRendersDualAndVisibilityInEveryOutputMode) {
  // Each output mode shows a different picture with dual and with visibility than plain DVR;
  // visibility says that its modulation is shared by the sequence.
  const std::string dual = "--technique dual --second phantom:tumour --r0 0.5 --a0 0.5 ";
  const std::string vis =
      "--technique visibility --functional phantom:tumour --window 500,2000 --visibility 1 ";
  for (const std::string mode : {"anaglyph-dubois", "side-by-side", "top-bottom", "mono-left"}) {
    const fs::path p = temp("plain.png"), d = temp("dual.png"), v = temp("vis.png");
    const std::string common = kView + "--tf phantom --mode " + mode + " --screenshot ";
    auto r = runCommand(common + p.string());
    ASSERT_EQ(r.status, 0) << r.err;
    r = runCommand(common + d.string() + " " + dual);
    ASSERT_EQ(r.status, 0) << mode << ": " << r.err;
    EXPECT_NE(r.err.find("[view] dual"), std::string::npos) << r.err;
    r = runCommand(common + v.string() + " " + vis + "--cue stereo_motion --frames 4");
    ASSERT_EQ(r.status, 0) << mode << ": " << r.err;
    EXPECT_NE(r.err.find("once for the sequence"), std::string::npos) << r.err;
    auto a = readImage(p.string()), b = readImage(d.string()), c = readImage(v.string());
    ASSERT_TRUE(a && b && c);
    ASSERT_EQ(a->width, b->width);
    EXPECT_GT(diffSum(*a, *b), 1.0) << mode;
    EXPECT_GT(diffSum(*a, *c), 1.0) << mode;
    fs::remove(p);
    fs::remove(d);
    fs::remove(v);
  }
}

TEST(TwoVolumeCli, ViewRefusesBadTwoVolumeOptionsWithOneLine) {
  // Missing second volumes, a per-ray histogram, a three-number X-ray window and absurd
  // parameters exit 2 with one line naming the option or file.
  for (const auto& [opts, says] : std::vector<std::pair<std::string, std::string>>{
           {"--technique dual", "--second"},
           {"--technique dual --second /nonexistent/pet.nii", "/nonexistent/pet.nii"},
           {"--technique visibility --functional phantom:tumour", "--window"},
           {"--technique visibility --functional phantom:tumour --window 500,2000 --histogram ray",
            "histogram roi"},
           {"--technique visibility --functional phantom:tumour --window 5000,6000",
            "--window 5000,6000"},
           {"--technique visibility --functional phantom:tumour --window 500,2000 --exponent -1",
            "--exponent"},
           {"--technique dual --second phantom:tumour --partial-storage -3", "--partial-storage"},
           {"--system xray --window 1,2,3", "--window"},
       }) {
    auto r = runCommand(kView + opts);
    EXPECT_EQ(r.status, 2) << opts << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << opts << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << opts << ": " << r.err;
  }
}

TEST(TwoVolumeCli, ViewDualFollowsTheCursorWithTheGivenPartialStorage) {
  // Dual's ROI follows the cursor two-stage, so view takes --partial-storage for it and says
  // the factor it keeps.
  const std::string dual = "--technique dual --second phantom:tumour --partial-storage 4 ";
  auto r = runCommand(kView + "--tf phantom --mode side-by-side " + dual);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("two-stage, n = 4"), std::string::npos) << r.err;
}

TEST(TwoVolumeCli, RealDataProtocolsCheckAndRunWithTheSimulatedObserver) {
  // The dual (spm152 + spmMotor, resampled) and visibility (spm12 T1 + PET, one grid)
  // protocols pass study check, run with the simulated observer and export each trial's
  // technique and parameters.
  if (!haveSpm()) GTEST_SKIP() << "shared data absent: " << DEPTHCUE_SHARED_DIR;
  for (const auto& [file, technique, key] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"dual_spm152_motor.json", "dual", "focus"},
           {"visibility_spm12.json", "visibility", "once_per_sequence"}}) {
    const std::string protocol = (kProtocols / file).string();
    auto c = runCommand(kExe + " study check " + protocol);
    ASSERT_EQ(c.status, 0) << file << ": " << c.err << c.out;
    const fs::path db = temp(technique + ".sqlite"), out = temp(technique + "_export");
    fs::remove(db);
    fs::remove_all(out);
    auto r = runCommand(kExe + " study run " + protocol + " --participant p1 --db " + db.string() +
                        " --simulated --seed 3 --quiet");
    ASSERT_EQ(r.status, 0) << file << ": " << r.err;
    auto e = runCommand(kExe + " study export --db " + db.string() + " --out " + out.string() +
                        " --quiet");
    ASSERT_EQ(e.status, 0) << e.err;
    std::ifstream csv(out / "trials.csv");
    std::stringstream text;
    text << csv.rdbuf();
    EXPECT_NE(text.str().find(technique), std::string::npos) << text.str();
    EXPECT_NE(text.str().find(key), std::string::npos) << text.str();
    // A scripted participant runs the protocol too (the headless presenter draws nothing; study
    // check above rendered a stimulus through the study window's scene construction).
    const fs::path script = temp(technique + ".txt"), db2 = temp(technique + "_scripted.sqlite");
    std::ofstream(script)
        << "0.2 aim 0 0 0.01\n0.4 confirm\ntrial\n0.2 aim 0 0 0.02\n0.4 confirm\n";
    fs::remove(db2);
    auto h = runCommand(kExe + " study run " + protocol + " --participant p2 --db " + db2.string() +
                        " --headless --script " + script.string() + " --quiet");
    EXPECT_EQ(h.status, 0) << file << ": " << h.err;
    fs::remove(db);
    fs::remove(db2);
    fs::remove(script);
    fs::remove_all(out);
  }
}

TEST(TwoVolumeCli, SecondVolumeIsCheckedOnlyWhereATechniqueReadsIt) {
  // A second volume that does not open or lies elsewhere in the world is refused by study
  // check naming its file, but only when a condition's technique reads it: all-plain protocols
  // never open it.
  const fs::path dir = temp("_protocols");
  fs::create_directories(dir);
  {
    std::ofstream(dir / "broken.nii") << "not a volume";
    std::ofstream far(dir / "far.nrrd", std::ios::binary);
    far << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nspace: left-posterior-superior\n"
           "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (5000,5000,5000)\n"
           "encoding: raw\n\n"
        << std::string(64, '\x40');
  }
  const auto write = [&](const std::string& second, const std::string& technique) {
    const fs::path p = dir / "p.json";
    std::ofstream(p) << R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:16", "features": "phantom", "second": ")" +
                            second + R"("}],
      "systems": [{"system": "volume", "dataset": "d", "settings": {"technique": )" +
                            technique + R"(}}],
      "cues": ["stereo"], "trials": {"per_condition": 1}})";
    return p.string();
  };
  auto plain = runCommand(kExe + " study check " + write("broken.nii", R"({"name": "plain"})"));
  EXPECT_EQ(plain.status, 0) << plain.err;
  for (const std::string second : {"broken.nii", "far.nrrd"}) {
    auto r = runCommand(kExe + " study check " + write(second, R"({"name": "dual"})"));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(second), std::string::npos) << r.err;
  }
  auto empty =
      runCommand(kExe + " study check " +
                 write("phantom:tumour", R"({"name": "visibility", "window": [5000, 6000]})"));
  EXPECT_EQ(empty.status, 2) << empty.err;
  EXPECT_NE(empty.err.find("visibility window"), std::string::npos) << empty.err;
  auto fine =
      runCommand(kExe + " study check " +
                 write("phantom:tumour", R"({"name": "visibility", "window": [500, 2000]})"));
  EXPECT_EQ(fine.status, 0) << fine.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dc
