// Issue 18's numerical edge cases of seed 001's probe, shared by the probe's tests: the
// plateau ρ at 0 and 1, the transition β at 0 and −100, a rounded cube (p = q = 64) and an
// octahedral slab (p = 1, q = 200), each with the other parameters at the paper's defaults.
#pragma once

#include <vector>

#include "volume/focal_probe.h"

namespace dc::volume::testing {

inline std::vector<ProbeParams> probeEdgeCases() {
  std::vector<ProbeParams> out(6);
  out[0].rho = 0.0;
  out[1].rho = 1.0;
  out[2].beta = 0.0;
  out[3].beta = -100.0;
  out[4].p = out[4].q = 64.0;
  out[5].p = 1.0;
  out[5].q = 200.0;
  return out;
}

}  // namespace dc::volume::testing
