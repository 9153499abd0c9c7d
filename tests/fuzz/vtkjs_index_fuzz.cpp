// libFuzzer: the vtk.js index.json parser on arbitrary text must return, never crash.
#include <cstddef>
#include <cstdint>

#include "volume/vtkjs_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto x = dc::volume::parseVtkJsIndex({reinterpret_cast<const char*>(data), size}, "index.json");
  if (!x && x.error().message.empty()) __builtin_trap();
  return 0;
}
