// libFuzzer: the NRRD header parser on arbitrary text must return, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "volume/nrrd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto h = dc::volume::parseNrrdHeader({reinterpret_cast<const char*>(data), size}, "fuzz.nrrd");
  if (!h && h.error().message.empty()) __builtin_trap();  // every failure says why
  return 0;
}
