#include "commands.h"

#include <cstdio>

namespace dc::cli {

int report(const Error& error) {
  std::fprintf(stderr, "depthcue: %s\n", error.str().c_str());
  return error.exitStatus();
}

}  // namespace dc::cli
