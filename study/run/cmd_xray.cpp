#include "study/run/commands.h"

namespace dc::cli {

void registerXray(Registry&) {}

}  // namespace dc::cli
