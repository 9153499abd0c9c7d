// The bad-input corpus of issue 14: every bad value and file below, through each command that
// reads it, exits 2 with one stderr line naming the option or file — never a signal, a hang
// (each case runs under a 60 s timeout) or exit 0.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_command.h"

namespace dc {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string args;   // after "depthcue "
  std::string named;  // what the one line must contain (the option or the file)
};

void expectRefused(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const auto r = runCommand("timeout -s KILL 60 " + std::string(DEPTHCUE_EXE) + " " + c.args +
                              " >/dev/null");
    SCOPED_TRACE(c.args);
    EXPECT_EQ(r.status, 2) << r.err;  // 137: killed by the timeout (a hang); 128+n: a signal
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_TRUE(r.err.starts_with("depthcue: ")) << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << r.err;
  }
}

std::string tmpOut() {
  return (fs::temp_directory_path() / "depthcue_corpus_never.png").string();
}

TEST(BadInputCorpus, NumericOptionsOutOfRangeOrNotFinite) {
  // Every numeric option has a checked range; NaN, ±inf and values past it are refused.
  const std::string drr = "xray drr phantom:head:16 --out " + tmpOut() + " ";
  const std::string render = "render phantom:head:16 --out " + tmpOut() + " ";
  const std::string stereo = render + "--stereo side-by-side ";
  expectRefused({
      {drr + "--step 1e-7", "--step"},
      {drr + "--step nan", "--step"},
      {drr + "--theta nan", "--theta"},
      {drr + "--theta 1e300", "--theta"},
      {drr + "--theta 120", "--theta"},  // past the default geometry's gantry range [0, 90]
      {drr + "--sequence 0:200:100", "--sequence"},
      {drr + "--scale nan", "--scale"},
      {drr + "--scale -1", "--scale"},
      {drr + "--place 1e308,0,0", "--place"},
      {drr + "--place 0,nan,0", "--place"},
      {drr + "--threads -1", "--threads"},
      {drr + "--binning 1e9", "--binning"},
      {render + "--azimuth nan", "--azimuth"},
      {render + "--elevation inf", "--elevation"},
      {render + "--distance -5", "--distance"},
      {render + "--fov nan", "--fov"},
      {render + "--step 1e-9", "--step"},
      {render + "--cue-strength 2", "--cue-strength"},
      {render + "--cue-strength nan", "--cue-strength"},
      {render + "--threads -1", "--threads"},
      {render + "--width 1e400", "--width"},
      {stereo + "--eye-separation -1", "--eye-separation"},
      {stereo + "--eye-separation nan", "--eye-separation"},
      {stereo + "--budget nan", "--budget"},
      {"xray project --theta nan --point 0,0,500", "--theta"},
      {"xray project --theta 1e300 --point 0,0,500", "--theta"},
      {"xray project --theta 0 --point 0,inf,500", "--point"},
      {"xray triangulate --view 1e300:1,2 --view 10:3,4", "--view 1e300:1,2"},
      {"xray triangulate --view nan:1,2 --view 10:3,4", "--view nan:1,2"},
      {"xray triangulate --view 5:nan,2 --view 10:3,4", "--view 5:nan,2"},
      {"xray plan --theta nan --volume phantom:head:16", "--theta"},
      {"xray plan --theta 0 --volume phantom:head:16 --parallax-px nan", "--parallax-px"},
      {"xray prepare /nonexistent --out /tmp/never --angles nan:1", "--angles"},
      {"study run protocols/demo.json --participant p --db /tmp/never.sqlite --simulated "
       "--seed -1",
       "--seed"},
      {"view phantom:head:16 --headless --azimuth nan", "--azimuth"},
      {"view phantom:head:16 --headless --eye-separation -1", "--eye-separation"},
  });
  EXPECT_FALSE(fs::exists(tmpOut()));
}

TEST(BadInputCorpus, RangesAreInTheHelp) {
  // The range of a numeric option is printed beside it in --help.
  const auto r = runCommand(std::string(DEPTHCUE_EXE) + " render --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--cue-strength FLOAT:in [0, 1]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--threads INT:integer in [0, 1024]"), std::string::npos) << r.out;
}

TEST(BadInputCorpus, BadVolumesThroughEveryCommandThatReadsThem) {
  // Absurd spacings and origins, a device as a data file, a FIFO or a device as the volume:
  // info, render, drr, plan and view refuse them naming the file, and never block on a FIFO.
  const fs::path bad = fs::path(DEPTHCUE_SOURCE_DIR) / "tests" / "data" / "bad";
  const fs::path fifo = fs::temp_directory_path() / "depthcue_corpus_fifo.nrrd";
  fs::remove(fifo);
  ASSERT_EQ(runCommand("mkfifo '" + fifo.string() + "'").status, 0);
  const std::vector<std::pair<std::string, std::string>> files = {
      {(bad / "nrrd_spacing_huge.nrrd").string(), "nrrd_spacing_huge.nrrd:5: spacings"},
      {(bad / "nrrd_spacing_tiny.nrrd").string(), "nrrd_spacing_tiny.nrrd:5: spacings"},
      {(bad / "nrrd_origin_huge.nrrd").string(), "nrrd_origin_huge.nrrd:6: "},
      {(bad / "nrrd_data_dev_zero.nhdr").string(), "/dev/zero is not a regular file"},
      {fifo.string(), fifo.filename().string() + ": is not a regular file"},
      {"/dev/zero", "/dev/zero: is not a regular file"},
  };
  std::vector<Case> cases;
  for (const auto& [file, named] : files) {
    const std::string q = "'" + file + "'";
    cases.push_back({"info " + q, named});
    cases.push_back({"render " + q + " --out " + tmpOut(), named});
    cases.push_back({"render " + q + " --out " + tmpOut() + " --stereo side-by-side", named});
    cases.push_back({"xray drr " + q + " --out " + tmpOut(), named});
    cases.push_back({"xray plan --theta 0 --parallax-px 10 --volume " + q, named});
    cases.push_back({"view " + q + " --headless --quit-after 1", named});
  }
  cases.push_back(
      {"xray prepare '" + fifo.string() + "' --out /tmp/never", fifo.filename().string()});
  cases.push_back({"render phantom:head:16 --out " + tmpOut() + " --tf '" + fifo.string() + "'",
                   fifo.filename().string()});
  expectRefused(cases);
  fs::remove(fifo);
  EXPECT_FALSE(fs::exists(tmpOut()));
}

}  // namespace
}  // namespace dc
