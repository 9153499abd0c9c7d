#include "study/run/commands.h"

namespace dc::cli {

void registerRender(Registry&) {}

}  // namespace dc::cli
