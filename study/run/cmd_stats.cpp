#include "study/run/commands.h"

namespace dc::cli {

void registerStats(Registry&) {}

}  // namespace dc::cli
