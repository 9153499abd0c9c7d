// libFuzzer: the DICOM element parser on arbitrary bytes must return, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <span>

#include "volume/dicom_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto s = dc::volume::parseDicom(std::as_bytes(std::span(data, size)), "fuzz.dcm");
  if (!s && s.error().message.empty()) __builtin_trap();
  return 0;
}
