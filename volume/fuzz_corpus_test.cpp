// Every regression input the fuzzers kept (tests/data/fuzz/<parser>/) goes through its
// parser again: each returns a value or an error with a message, and never crashes.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "volume/dicom_io.h"
#include "volume/metaimage_io.h"
#include "volume/nifti_io.h"
#include "volume/nrrd_io.h"
#include "volume/raw_io.h"
#include "volume/vtkjs_io.h"

namespace dc::volume {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(DEPTHCUE_SOURCE_DIR) / "tests" / "data" / "fuzz";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Runs parse on every file of one corpus folder; returns how many it replayed.
int replay(const char* folder, const std::function<std::string(const std::string&)>& parse) {
  int n = 0;
  if (!fs::is_directory(kCorpus / folder)) return 0;
  for (const auto& e : fs::directory_iterator(kCorpus / folder)) {
    const std::string error = parse(slurp(e.path()));
    EXPECT_NE(error, "(empty message)") << e.path();
    ++n;
  }
  return n;
}

// The corpus files on disk: every regular file below the corpus folder but its README.
int filesOnDisk() {
  int n = 0;
  if (!fs::is_directory(kCorpus)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(kCorpus))
    if (e.is_regular_file() && e.path() != kCorpus / "README.md") ++n;
  return n;
}

template <class R>
std::string outcome(const R& r) {
  if (r) return {};
  return r.error().message.empty() ? "(empty message)" : r.error().message;
}

TEST(FuzzCorpus, EveryRegressionInputParsesOrFailsCleanly) {
  // Every file of the corpus is replayed through its parser and returns; none is left out.
  const int onDisk = filesOnDisk();
  ASSERT_GT(onDisk, 0) << kCorpus << " is missing or empty";
  std::map<std::string, int> replayed;
  const auto replayFolder = [&](const char* folder,
                                const std::function<std::string(const std::string&)>& parse) {
    replayed[folder] = replay(folder, parse);
  };
  replayFolder("nrrd_header",
               [](const std::string& s) { return outcome(parseNrrdHeader(s, "corpus.nrrd")); });
  replayFolder("nifti_header", [](const std::string& s) {
    return outcome(parseNiftiHeader(std::as_bytes(std::span(s)), "corpus.nii"));
  });
  replayFolder("metaimage_header",
               [](const std::string& s) { return outcome(parseMetaImageHeader(s, "corpus.mha")); });
  replayFolder("raw_sidecar",
               [](const std::string& s) { return outcome(parseRawSidecar(s, "corpus.json")); });
  replayFolder("vtkjs_index",
               [](const std::string& s) { return outcome(parseVtkJsIndex(s, "index.json")); });
  replayFolder("dicom_header", [](const std::string& s) {
    return outcome(parseDicom(std::as_bytes(std::span(s)), "corpus.dcm"));
  });
  const auto tmp = fs::temp_directory_path() / "depthcue_corpus_volume_file";
  replayFolder("volume_file", [&](const std::string& s) {
    if (s.empty()) return std::string();
    const int which = static_cast<unsigned char>(s[0]) % 3;
    const std::string path = tmp.string() + (which == 0 ? ".nrrd" : which == 1 ? ".nii" : ".mha");
    std::ofstream(path, std::ios::binary).write(s.data() + 1, std::streamsize(s.size() - 1));
    return which == 0   ? outcome(readNrrd(path))
           : which == 1 ? outcome(readNifti(path))
                        : outcome(readMetaImage(path));
  });
  int total = 0;
  for (const auto& [folder, n] : replayed) {
    EXPECT_GT(n, 0) << "no input replayed from " << (kCorpus / folder);
    total += n;
  }
  EXPECT_EQ(total, onDisk) << "corpus files outside the seven replayed folders";
}

}  // namespace
}  // namespace dc::volume
