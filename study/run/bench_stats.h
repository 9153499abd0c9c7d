// depthcue bench stats: digits against certified values (NIST StRD) beside run time and
// memory, and the time of a 10^6-trial analysis.
#pragma once

#include "study/run/commands.h"

namespace dc::study::cli {

void registerStatsBench(Registry& r);

}  // namespace dc::study::cli
