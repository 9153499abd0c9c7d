#include "study/run/commands.h"

namespace dc::cli {

void registerStudy(Registry&) {}

}  // namespace dc::cli
