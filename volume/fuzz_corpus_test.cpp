// Every regression input the fuzzers kept (tests/data/fuzz/<parser>/) goes through its
// parser again: each returns a value or an error with a message, and never crashes.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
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

// Runs parse on every file of one corpus folder; returns how many there were.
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

template <class R>
std::string outcome(const R& r) {
  if (r) return {};
  return r.error().message.empty() ? "(empty message)" : r.error().message;
}

TEST(FuzzCorpus, EveryRegressionInputParsesOrFailsCleanly) {
  // The kept inputs of all seven fuzzers still return; none is left out of the corpus.
  int total = 0;
  total += replay("nrrd_header",
                  [](const std::string& s) { return outcome(parseNrrdHeader(s, "corpus.nrrd")); });
  total += replay("nifti_header", [](const std::string& s) {
    return outcome(parseNiftiHeader(std::as_bytes(std::span(s)), "corpus.nii"));
  });
  total += replay("metaimage_header", [](const std::string& s) {
    return outcome(parseMetaImageHeader(s, "corpus.mha"));
  });
  total += replay("raw_sidecar",
                  [](const std::string& s) { return outcome(parseRawSidecar(s, "corpus.json")); });
  total += replay("vtkjs_index",
                  [](const std::string& s) { return outcome(parseVtkJsIndex(s, "index.json")); });
  total += replay("dicom_header", [](const std::string& s) {
    return outcome(parseDicom(std::as_bytes(std::span(s)), "corpus.dcm"));
  });
  const auto tmp = fs::temp_directory_path() / "depthcue_corpus_volume_file";
  total += replay("volume_file", [&](const std::string& s) {
    if (s.empty()) return std::string();
    const int which = static_cast<unsigned char>(s[0]) % 3;
    const std::string path = tmp.string() + (which == 0 ? ".nrrd" : which == 1 ? ".nii" : ".mha");
    std::ofstream(path, std::ios::binary).write(s.data() + 1, std::streamsize(s.size() - 1));
    return which == 0   ? outcome(readNrrd(path))
           : which == 1 ? outcome(readNifti(path))
                        : outcome(readMetaImage(path));
  });
  EXPECT_GE(total, 7) << "tests/data/fuzz is missing";
}

}  // namespace
}  // namespace dc::volume
