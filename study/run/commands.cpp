#include "study/run/commands.h"

#include <cstdio>

namespace dc::study::cli {

int report(const Error& error) {
  std::fprintf(stderr, "depthcue: %s\n", error.str().c_str());
  return error.exitStatus();
}

}  // namespace dc::study::cli
