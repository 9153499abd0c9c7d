// libFuzzer: the raw-data JSON sidecar parser on arbitrary text must return, never crash.
#include <cstddef>
#include <cstdint>

#include "volume/raw_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto s = dc::volume::parseRawSidecar({reinterpret_cast<const char*>(data), size}, "fuzz.json");
  if (!s && s.error().message.empty()) __builtin_trap();
  return 0;
}
