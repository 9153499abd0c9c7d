// libFuzzer: the NIfTI-1 header parser on arbitrary 348+ bytes must return, never crash.
#include <cstddef>
#include <cstdint>
#include <span>

#include "volume/nifti_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto h = dc::volume::parseNiftiHeader(std::as_bytes(std::span(data, size)), "fuzz.nii");
  if (!h && h.error().message.empty()) __builtin_trap();
  return 0;
}
