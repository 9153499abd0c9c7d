// libFuzzer: the MetaImage header parser on arbitrary text must return, never crash.
#include <cstddef>
#include <cstdint>

#include "volume/metaimage_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto h =
      dc::volume::parseMetaImageHeader({reinterpret_cast<const char*>(data), size}, "fuzz.mha");
  if (!h && h.error().message.empty()) __builtin_trap();
  return 0;
}
