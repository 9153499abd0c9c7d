// The bad-input corpus of issue 14: every bad value and file below, through each command that
// reads it, exits 2 with one stderr line naming the option or file — never a signal, a hang
// (each case runs under a 60 s timeout) or exit 0. Every kind of input file goes through every
// command that reads it as a FIFO, a folder, a device, a missing, empty and truncated file, and
// with absurd numbers.
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_command.h"
#include "volume/image.h"

namespace dc {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string args;   // after "depthcue "
  std::string named;  // what the one line must contain (the option or the file)
};

void expectRefused(const std::vector<Case>& cases) {
  // Four at a time: a refused case costs its process start, not work.
  std::vector<CommandResult> results(cases.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < 4; ++w) {
    workers.emplace_back([&] {
      for (std::size_t i; (i = next++) < cases.size();) {
        results[i] = runCommand("timeout -s KILL 60 " + std::string(DEPTHCUE_EXE) + " " +
                                cases[i].args + " >/dev/null");
      }
    });
  }
  for (std::thread& t : workers) t.join();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const CommandResult& r = results[i];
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
  // Empty, truncated, absurd spacings and origins, a device as a data file, an empty folder, a
  // FIFO or a device as the volume: info, render, drr, plan and view refuse them naming the
  // file, and never block on a FIFO.
  const fs::path bad = fs::path(DEPTHCUE_SOURCE_DIR) / "tests" / "data" / "bad";
  const fs::path fifo = fs::temp_directory_path() / "depthcue_corpus_fifo.nrrd";
  fs::remove(fifo);
  ASSERT_EQ(runCommand("mkfifo '" + fifo.string() + "'").status, 0);
  const fs::path empty = fs::temp_directory_path() / "depthcue_corpus_empty.nrrd";
  const fs::path folder = fs::temp_directory_path() / "depthcue_corpus_empty_folder";
  std::ofstream(empty).close();
  fs::create_directories(folder);
  const std::vector<std::pair<std::string, std::string>> files = {
      {empty.string(), empty.string() + ": "},
      {(bad / "nrrd_truncated.nrrd").string(), "nrrd_truncated.nrrd: "},
      {folder.string(), folder.string()},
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
  fs::remove(empty);
  fs::remove(folder);
  EXPECT_FALSE(fs::exists(tmpOut()));
}

// Bad files of every kind, each run through every command that reads that kind.
class BadFileCorpus : public ::testing::Test {
 protected:
  struct BadFile {
    std::string path;
    std::string named;         // what the one line must contain
    bool everyCommand = true;  // else through the first command only (same reader, same check)
  };

  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("depthcue_corpus_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    never_ = (dir_ / "never").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // The kinds every reader refuses, whatever it reads: a FIFO, a folder, a device, a missing
  // file and (unless it is valid for the kind) an empty one, all named by the path.
  std::vector<BadFile> unreadable(const std::string& ext, bool emptyIsBad = true) {
    const std::string fifo = (dir_ / ("fifo" + ext)).string();
    EXPECT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string folder = (dir_ / ("folder" + ext)).string();
    fs::create_directories(folder);
    std::vector<BadFile> out = {{fifo, fifo + ": is not a regular file"},
                                {folder, folder},
                                {"/dev/zero", "/dev/zero", false},
                                {(dir_ / ("missing" + ext)).string(), "missing" + ext, false}};
    if (emptyIsBad) out.push_back({write("empty" + ext, ""), "empty" + ext});
    return out;
  }
  // Each file through each command; "{}" in a command stands for the file's quoted path.
  void expectAllRefused(const std::vector<BadFile>& files,
                        const std::vector<std::string>& commands) {
    std::vector<Case> cases;
    for (const BadFile& f : files) {
      for (std::string c : commands) {
        if (!f.everyCommand && c != commands.front()) break;
        c.replace(c.find("{}"), 2, "'" + f.path + "'");
        cases.push_back({c, f.named});
      }
    }
    expectRefused(cases);
    EXPECT_FALSE(fs::exists(never_)) << "a refused command wrote its output";
  }
  std::string image() {
    const std::string path = (dir_ / "frame.png").string();
    if (!fs::exists(path)) {
      EXPECT_TRUE(volume::writeImage(path, volume::Image(16, 16, 1)));
    }
    return path;
  }

  fs::path dir_;
  std::string never_;  // an output path no refused command may create
};

TEST_F(BadFileCorpus, TransferFunctions) {
  // --tf of render and view: every bad file exits 2 naming it (1e999 and 1e300 values too).
  auto files = unreadable(".json");
  files.push_back({write("cut.json", R"({"colour": [[0, 0, 0)"), "cut.json: not valid JSON"});
  files.push_back({write("e999.json", R"({"colour": [[1e999, 0, 0, 0]], "opacity": [[0, 0]]})"),
                   "e999.json: not valid JSON"});
  files.push_back({write("e300.json", R"({"colour": [[1e300, 0, 0, 0]], "opacity": [[0, 0]]})"),
                   "e300.json: colour point value", false});
  files.push_back({write("ds.json", R"({"colour": [[0, 0, 0, 0]], "opacity": [[0, 0]],
                                        "reference_spacing": 1e-300})"),
                   "ds.json: reference_spacing", false});
  expectAllRefused(files, {"render phantom:head:16 --out " + never_ + ".png --tf {}",
                           "view phantom:head:16 --headless --quit-after 1 --screenshot " + never_ +
                               ".png --tf {}"});
}

TEST_F(BadFileCorpus, GeometryFiles) {
  // --geometry of project, triangulate, plan, drr and the X-ray view: every bad file exits 2
  // naming it, absurd distances and pitches naming the field.
  auto files = unreadable(".json");
  files.push_back({write("cut.json", R"({"source_to_detector_mm": 13)"), "cut.json: not valid"});
  files.push_back(
      {write("e400.json", R"({"source_to_detector_mm": 1e400})"), "e400.json: not valid JSON"});
  files.push_back({write("far.json", R"({"source_to_detector_mm": 1e300})"),
                   "far.json: \"source_to_detector_mm\" must be in [1, 100000]"});
  files.push_back({write("pitch.json", R"({"pixel_pitch_mm": 1e-300})"),
                   "pitch.json: \"pixel_pitch_mm\" must be in [0.001, 100]", false});
  files.push_back({write("centre.json", R"({"centre_of_rotation_mm": [1e300, 800]})"),
                   "centre.json: \"centre_of_rotation_mm\"", false});
  expectAllRefused(files,
                   {"xray project --theta 0 --point 0,0,500 --geometry {}",
                    "xray triangulate --view 5:1,2 --view 10:3,4 --geometry {}",
                    "xray plan --theta 0 --parallax-px 10 --volume phantom:head:16 --geometry {}",
                    "xray drr phantom:head:16 --out " + never_ + ".png --geometry {}",
                    "view phantom:head:16 --system xray --headless --quit-after 1 --screenshot " +
                        never_ + ".png --geometry {}"});
}

TEST_F(BadFileCorpus, DisplayProfiles) {
  // --display of a rendered stereo pair and of the view: bad files and absurd sizes exit 2.
  auto files = unreadable(".json");
  const std::string good = R"("resolution_px": [100, 100], "viewing_distance_mm": 500)";
  files.push_back({write("cut.json", R"({"screen_mm": [400, 3)"), "cut.json: not valid JSON"});
  files.push_back({write("e400.json", R"({"screen_mm": [1e400, 300], )" + good + "}"),
                   "e400.json: not valid JSON"});
  files.push_back({write("wide.json", R"({"screen_mm": [1e300, 300], )" + good + "}"),
                   "wide.json: \"screen_mm\" must be millimetres in [1, 1e5]"});
  files.push_back({write("far.json", R"({"screen_mm": [400, 300], "resolution_px": [100, 100],
                                         "viewing_distance_mm": 1e300})"),
                   "far.json: \"viewing_distance_mm\" must be a number in [1, 1e5]", false});
  expectAllRefused(
      files, {"render phantom:head:16 --out " + never_ + ".png --stereo side-by-side --display {}",
              "view phantom:head:16 --headless --quit-after 1 --screenshot " + never_ +
                  ".png --display {}"});
}

TEST_F(BadFileCorpus, CursorScripts) {
  // --script of a headless study run: bad scripts exit 2 at file:line before any database.
  auto files = unreadable(".txt");
  files.push_back({write("cut.txt", "0.5 move 0.1 0.2"), "cut.txt:1: move needs three numbers"});
  files.push_back({write("late.txt", "1e300 confirm\n"), "late.txt:1: time 1e+300 s is outside"});
  files.push_back({write("aim.txt", "0.5 aim 1e300 0 0\n1 confirm\n"),
                   "aim.txt:1: aim offsets are unit-cube lengths in [-1, 1]"});
  files.push_back({write("huge.txt", "0.5 move 0 0 1e400\n1 confirm\n"),
                   "huge.txt:1: \"1e400\" is not a finite number"});
  const std::string protocol = std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/demo.json";
  expectAllRefused(files, {"study run " + protocol + " --participant p --db " + never_ +
                           " --headless --script {}"});
}

TEST_F(BadFileCorpus, ViewScripts) {
  // --input of view --headless: bad scripts and absurd frames or positions exit 2 at file:line.
  auto files = unreadable(".txt", false);  // an empty script is no input, which is valid
  files.push_back({write("cut.txt", "0 move 10"), "cut.txt:1: move needs X Y"});
  files.push_back({write("frame.txt", "1e300 click\n"), "frame.txt:1: the frame must be"});
  files.push_back({write("move.txt", "0 move 1e300 0\n"), "move.txt:1: move needs X Y window"});
  files.push_back({write("scroll.txt", "0 scroll 1e300\n"), "scroll.txt:1: scroll needs DY"});
  expectAllRefused(files, {"view phantom:head:16 --headless --quit-after 1 --screenshot " + never_ +
                           ".png --input {}"});
}

TEST_F(BadFileCorpus, MarkerFiles) {
  // --markers of xray prepare: bad marker files exit 2 naming them, before anything is written.
  auto files = unreadable(".json");
  files.push_back({write("cut.json", R"({"markers": {"a": [1, )"), "cut.json: not valid JSON"});
  files.push_back(
      {write("e400.json", R"({"markers": {"a": [1e400, 2]}})"), "e400.json: not valid JSON"});
  files.push_back({write("far.json", R"({"markers": {"a": [1e300, 2]}})"),
                   "far.json: marker \"a\" must be [u, v] (pixels within ±2^20)"});
  expectAllRefused(files, {"xray prepare '" + image() + "' --out " + never_ + " --markers {}"});
}

TEST_F(BadFileCorpus, ImageFilesAndSequenceIndexes) {
  // Images of xray prepare and sequence.json indexes of the X-ray view: bad files exit 2.
  auto images = unreadable(".png");
  const std::string png = image();
  std::ifstream in(png, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  images.push_back({write("cut.png", bytes.substr(0, bytes.size() / 2)), "cut.png: "});
  images.push_back({write("text.png", "not an image"), "text.png: "});
  expectAllRefused(images, {"xray prepare {} --out " + never_});

  std::vector<BadFile> indexes = {
      {write("empty.json", ""), "empty.json: not a JSON object"},
      {write("cut.json", R"({"frames": [{"file": )"), "cut.json: not a JSON object"},
      {write("e400.json", R"({"frames": [{"file": "frame.png", "theta_deg": 1e400}]})"),
       "e400.json: not a JSON object"},
      {write("theta.json", R"({"frames": [{"file": "frame.png", "theta_deg": 1e300}]})"),
       "theta.json: frame 0: \"theta_deg\" must be in [-180, 180]"},
      {write("marker.json", R"({"frames": [{"file": "frame.png", "theta_deg": 0}],
                                "markers": {"a": [[1e300, 0]]}})"),
       "marker.json: marker \"a\" positions must be [u, v]"},
  };
  const std::string geometry =
      std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/geometry/head_phantom.json";
  expectAllRefused(indexes, {"view {} --system xray --headless --quit-after 1 --screenshot " +
                             never_ + ".png --geometry " + geometry});
}

TEST_F(BadFileCorpus, CsvTables) {
  // --csv of stats anova and pearson: bad tables exit 2 naming the file (and line, column).
  auto files = unreadable(".csv");
  files.push_back({write("cut.csv", "g,v,w\nA,1,2\nA,2,3\nB,3"), "cut.csv:4: row has 2 fields"});
  files.push_back({write("huge.csv", "g,v,w\nA,1,2\nA,2,3\nB,1e400,4\nB,4,5\n"),
                   "huge.csv:4: column 'v': value '1e400' is beyond the range of a double"});
  expectAllRefused(
      files, {"stats anova --csv {} --group g --value v", "stats pearson --csv {} --x v --y w"});
}

TEST_F(BadFileCorpus, Protocols) {
  // Protocols of study run, study check and demo: bad files and 1e400 exit 2 at file:line.
  auto files = unreadable(".json");
  const std::string demo = R"({"format": "depthcue-protocol", "version": 1, "name": "x",
    "datasets": [{"id": "head", "source": "phantom:head:16", "features": "phantom"}],
    "systems": [{"system": "volume", "dataset": "head"}], "cues": ["stereo"],
    "trials": {"per_condition": 1, "time_limit_s": LIMIT}})";
  auto with = [&](const std::string& limit) {
    std::string t = demo;
    return t.replace(t.find("LIMIT"), 5, limit);
  };
  files.push_back({write("cut.json", demo.substr(0, 80)), "cut.json:"});
  files.push_back({write("e400.json", with("1e400")), "e400.json:4: not valid JSON"});
  files.push_back({write("long.json", with("1e300")), "long.json:4: ", false});
  files.push_back({write("nan.json", with("NaN")), "nan.json:4: not valid JSON", false});
  expectAllRefused(files, {"study run {} --participant p --db " + never_ + " --simulated",
                           "study check {}", "demo --no-images --protocol {} --out " + never_});
}

TEST_F(BadFileCorpus, StudyDatabases) {
  // --db of study run and export: a FIFO, a device or a damaged file exits 2 naming it and is
  // never written to.
  auto files = unreadable(".sqlite", false);  // an empty file is a new database for run
  files.erase(files.begin() + 3);             // a missing --db is a new database for run
  files.push_back(
      {write("cut.sqlite", std::string("SQLite format 3\0", 16) + std::string(84, '\1')),
       "cut.sqlite: "});
  const std::string protocol = std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/demo.json";
  expectAllRefused(files, {"study run " + protocol + " --participant p --simulated --db {}",
                           "study export --out " + never_ + " --db {}"});
  EXPECT_EQ(fs::file_size(dir_ / "cut.sqlite"), 100u);
}

}  // namespace
}  // namespace dc
