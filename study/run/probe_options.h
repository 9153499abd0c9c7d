// Seed 001's focal probe on the command line (`depthcue render|view --technique probe`):
// --probe-centre, --probe-size, --probe-rotation, --p, --q, --rho, --beta. Unset options keep
// the paper's defaults (volume::ProbeParams); given with another technique they are refused.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <CLI/CLI.hpp>

#include "volume/base/result.h"
#include "volume/focal_probe.h"

namespace dc::study::cli {

struct ProbeOptions {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> centre, size, rotationDeg;  // empty: not given
  double p = kUnset, q = kUnset, rho = kUnset, beta = kUnset;
  [[nodiscard]] bool anyGiven() const {
    return !centre.empty() || !size.empty() || !rotationDeg.empty() || !std::isnan(p) ||
           !std::isnan(q) || !std::isnan(rho) || !std::isnan(beta);
  }
};

void addProbeOptions(CLI::App* sub, ProbeOptions& o);
// The probe's parameters over the defaults, checked (checkProbe's ranges).
[[nodiscard]] Result<volume::ProbeParams> probeParams(const ProbeOptions& o);

}  // namespace dc::study::cli
