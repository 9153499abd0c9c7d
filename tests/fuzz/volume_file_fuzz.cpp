// libFuzzer: whole files through the NRRD, NIfTI and MetaImage readers (headers, gzip
// streams, sizes against data). The first byte picks the reader; the rest is the file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "volume/metaimage_io.h"
#include "volume/nifti_io.h"
#include "volume/nrrd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const std::string base =
      (std::filesystem::temp_directory_path() / ("depthcue_fuzz_" + std::to_string(getpid())))
          .string();
  const int which = data[0] % 3;
  const std::string path = base + (which == 0 ? ".nrrd" : which == 1 ? ".nii" : ".mha");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  auto v = which == 0   ? dc::volume::readNrrd(path)
           : which == 1 ? dc::volume::readNifti(path)
                        : dc::volume::readMetaImage(path);
  if (!v && v.error().message.empty()) __builtin_trap();
  std::remove(path.c_str());
  return 0;
}
