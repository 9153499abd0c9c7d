// The documentation's examples run: every fenced shell block marked `sh test` in README.md and
// protocols/README.md succeeds in a fresh folder against the built executable, and a protocol
// written from protocols/README.md alone (tests/data/protocols/from_readme.json) loads and runs
// with the simulated observer.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/run_command.h"

namespace dc {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = DEPTHCUE_SOURCE_DIR;
const fs::path kExe = DEPTHCUE_EXE;

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Block {
  std::string body;
  int line = 0;
};

// The bodies of the blocks fenced as ```sh test.
std::vector<Block> testedShellBlocks(const std::string& text) {
  std::vector<Block> out;
  std::istringstream in(text);
  bool open = false, tested = false;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!line.starts_with("```")) {
      if (open && tested) out.back().body += line + "\n";
      continue;
    }
    if (open) {
      open = false;
      continue;
    }
    open = true;
    tested = line.substr(3) == "sh test";
    if (tested) out.push_back({"", n});
  }
  return out;
}

class TempFolder {
 public:
  TempFolder() {
    path_ = fs::temp_directory_path() / ("depthcue_readme_" + std::to_string(getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
    fs::create_directory_symlink(kSource / "protocols", path_ / "protocols");
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

CommandResult runBlock(const fs::path& dir, const std::string& body) {
  const std::string path = kExe.parent_path().string() + ":" + std::getenv("PATH");
  return runCommand("cd " + quoted(dir.string()) + " && PATH=" + quoted(path) +
                    " bash -e -o pipefail -c " + quoted(body));
}

TEST(ReadmeExamples, TestedShellBlocksRun) {
  // Every `sh test` block of README.md and protocols/README.md exits 0 in a fresh folder.
  int blocks = 0;
  for (const fs::path& doc : {kSource / "README.md", kSource / "protocols" / "README.md"}) {
    for (const Block& b : testedShellBlocks(readText(doc))) {
      TempFolder dir;
      const CommandResult r = runBlock(dir.path(), b.body);
      EXPECT_EQ(r.status, 0) << doc.filename() << ":" << b.line << "\n" << b.body << r.err;
      ++blocks;
    }
  }
  EXPECT_GE(blocks, 2);
}

TEST(ReadmeExamples, BlockExtractionSkipsUnmarkedBlocks) {
  // Only blocks fenced as `sh test` are run, and a failing one is reported as failing.
  const auto blocks =
      testedShellBlocks("```\nrm -rf x\n```\n```sh test\nfalse\n```\n```sh\nls\n```\n");
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].body, "false\n");
  EXPECT_EQ(blocks[0].line, 4);
  TempFolder dir;
  EXPECT_NE(runBlock(dir.path(), blocks[0].body).status, 0);
}

TEST(ReadmeExamples, ProtocolWrittenFromTheReferenceRuns) {
  // A protocol written from protocols/README.md alone passes study check and runs to the end with
  // the simulated observer: 2 systems × 2 cues × 2 trials exported.
  TempFolder dir;
  const std::string protocol = (kSource / "tests/data/protocols/from_readme.json").string();
  const CommandResult r =
      runBlock(dir.path(), "depthcue study check " + quoted(protocol) + "\ndepthcue study run " +
                               quoted(protocol) +
                               " --participant p1 --db s.sqlite --simulated --seed 5 --quiet"
                               "\ndepthcue study export --db s.sqlite --out export\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = readText(dir.path() / "export" / "trials.csv");
  const auto rows = std::count(csv.begin(), csv.end(), '\n');
  EXPECT_EQ(rows, 1 + 8) << csv;
  EXPECT_NE(csv.find("volume"), std::string::npos);
  EXPECT_NE(csv.find("xray"), std::string::npos);
}

}  // namespace
}  // namespace dc
