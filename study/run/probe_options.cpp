#include "study/run/probe_options.h"

#include "study/run/option_checks.h"
#include "volume/base/format.h"

namespace dc::study::cli {
using namespace dc::volume;

void addProbeOptions(CLI::App* sub, ProbeOptions& o) {
  const ProbeParams d;
  sub->add_option("--probe-centre", o.centre,
                  "probe: centre X,Y,Z in the volume's unit cube (default 0.5,0.5,0.5)")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(-10, 10));
  sub->add_option("--probe-size", o.size,
                  strf("probe: half-axes S or SX,SY,SZ as fractions of the largest edge "
                       "(default %g)",
                       d.size.x))
      ->delimiter(',')
      ->expected(1, 3)
      ->check(realIn(1e-6, 100));
  sub->add_option("--probe-rotation", o.rotationDeg,
                  "probe: rotation RX,RY,RZ in degrees about the x, y then z axis (default 0)")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(-360, 360));
  sub->add_option("--p", o.p, strf("probe: exponent p of the pq-norm (default %g)", d.p))
      ->check(realIn(1, 1000));
  sub->add_option("--q", o.q, strf("probe: exponent q of the pq-norm (default %g)", d.q))
      ->check(realIn(1, 1000));
  sub->add_option("--rho", o.rho, strf("probe: focus plateau rho (default %g)", d.rho))
      ->check(realIn(0, 1));
  sub->add_option("--beta", o.beta,
                  strf("probe: focus-to-context transition beta (default %g)", d.beta))
      ->check(realIn(-100, 100));
}

Result<ProbeParams> probeParams(const ProbeOptions& o) {
  ProbeParams p;
  if (!o.centre.empty()) {
    if (o.centre.size() != 3) return badUsage("--probe-centre needs three numbers X,Y,Z");
    p.centre = {o.centre[0], o.centre[1], o.centre[2]};
  }
  if (o.size.size() == 1) {
    p.size = glm::dvec3(o.size[0]);
  } else if (o.size.size() == 3) {
    p.size = {o.size[0], o.size[1], o.size[2]};
  } else if (!o.size.empty()) {
    return badUsage("--probe-size needs one number S or three SX,SY,SZ");
  }
  if (!o.rotationDeg.empty()) {
    if (o.rotationDeg.size() != 3) return badUsage("--probe-rotation needs three angles RX,RY,RZ");
    p.rotationDeg = {o.rotationDeg[0], o.rotationDeg[1], o.rotationDeg[2]};
  }
  if (!std::isnan(o.p)) p.p = o.p;
  if (!std::isnan(o.q)) p.q = o.q;
  if (!std::isnan(o.rho)) p.rho = o.rho;
  if (!std::isnan(o.beta)) p.beta = o.beta;
  if (auto ok = checkProbe(p); !ok) return std::unexpected(ok.error());
  return p;
}

}  // namespace dc::study::cli
