#include "study/run/commands.h"

namespace dc::cli {

void registerView(Registry&) {}

}  // namespace dc::cli
