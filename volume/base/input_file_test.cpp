#include "volume/base/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace dc {
namespace {

namespace fs = std::filesystem;

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dc_input_file_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(InputFileTest, RegularFilesAreReadWhole) {
  // A regular file is read byte for byte, empty files included; the size is what was written.
  const std::string text = path("a.txt"), empty = path("empty.txt");
  std::ofstream(text, std::ios::binary) << "line 1\r\nline 2";
  std::ofstream(empty).close();
  auto t = readTextFile(text);
  ASSERT_TRUE(t) << t.error().str();
  EXPECT_EQ(*t, "line 1\r\nline 2");
  auto s = fileSize(text);
  ASSERT_TRUE(s);
  EXPECT_EQ(*s, 14u);
  auto e = readTextFile(empty);
  ASSERT_TRUE(e) << e.error().str();
  EXPECT_TRUE(e->empty());
  auto f = openInputFile(text);
  ASSERT_TRUE(f) << f.error().str();
  char c = 0;
  EXPECT_EQ(std::fread(&c, 1, 1, f->get()), 1u);
  EXPECT_EQ(c, 'l');
}

TEST_F(InputFileTest, FifosDevicesFoldersAndMissingFilesAreBadInputNamingThem) {
  // None of them is opened (a FIFO would block): each is bad input with the path as its file.
  const std::string fifo = path("pipe.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const struct {
    std::string path, message;
  } cases[] = {
      {fifo, "is not a regular file (a device, FIFO or socket)"},
      {"/dev/zero", "is not a regular file (a device, FIFO or socket)"},
      {dir_.string(), "is a folder, not a file"},
      {path("missing.json"), "file does not exist"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.path);
    for (const auto& error :
         {fileSize(c.path).error(), openInputFile(c.path).error(), readTextFile(c.path).error()}) {
      EXPECT_EQ(error.code, ErrorCode::kBadInput);
      EXPECT_EQ(error.exitStatus(), 2);
      EXPECT_EQ(error.file, c.path);
      EXPECT_EQ(error.message, c.message);
    }
  }
}

TEST_F(InputFileTest, FileAboveTheLimitIsRefusedBeforeReading) {
  // A file larger than the caller's limit is bad input stating both sizes.
  const std::string big = path("big.csv");
  std::ofstream(big) << std::string(1000, 'x');
  EXPECT_TRUE(readTextFile(big, 1000));
  auto r = readTextFile(big, 999);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kBadInput);
  EXPECT_EQ(r.error().str(), big + ": is 1000 bytes, more than the 999 this kind of file may hold");
}

}  // namespace
}  // namespace dc
