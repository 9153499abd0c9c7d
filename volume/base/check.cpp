#include "volume/base/check.h"

#include <cstdio>
#include <cstdlib>

namespace dc::detail {

void checkFailed(const char* file, int line, const char* expression, const std::string& operands) {
  if (operands.empty())
    std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, expression);
  else
    std::fprintf(stderr, "%s:%d: check failed: %s (%s)\n", file, line, expression,
                 operands.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace dc::detail
