#include "xray/drr.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "volume/base/format.h"
#include "volume/base/parallel_for.h"
#include "volume/data_units.h"
#include "volume/otsu.h"
#include "volume/patient_frame.h"
#include "xray/lodox_projection.h"

namespace dc::xray {
using namespace dc::volume;
namespace {

// Clips the line o + t·d to the box [lo, hi] (slab method); false when it misses.
bool clipToBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi,
               double& t0, double& t1) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-300) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

}  // namespace

double AttenuationMap::muPerMm(double value) const {
  const double u = valueScale * value + valueOffset;
  const double mu =
      kind == Kind::kLinear ? linearScalePerMm * u : muWaterPerMm * (1.0 + u / 1000.0);
  return std::max(0.0, mu);
}

Result<AttenuationMap> parseAttenuation(const std::string& spec, const std::string& option) {
  AttenuationMap m;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind == "auto") {
    m.kind = AttenuationMap::Kind::kAuto;
  } else if (kind == "hu") {
    m.kind = AttenuationMap::Kind::kHounsfield;
  } else if (kind == "linear") {
    m.kind = AttenuationMap::Kind::kLinear;
  } else {
    return badUsage(option +
                    " must be auto[:MU_WATER_PER_MM], hu[:MU_WATER_PER_MM] or "
                    "linear[:SCALE_PER_MM], not \"" +
                    spec + "\"");
  }
  if (colon != std::string::npos) {
    char* end = nullptr;
    const std::string num = spec.substr(colon + 1);
    double v = std::strtod(num.c_str(), &end);
    if (num.empty() || *end != '\0' || !std::isfinite(v) || !(v > 0) || v > 1e3)
      return badUsage(option + ": the coefficient must be a positive number up to 1000, not \"" +
                      num + "\"");
    (m.kind == AttenuationMap::Kind::kLinear ? m.linearScalePerMm : m.muWaterPerMm) = v;
  }
  return m;
}

glm::dmat3 scannerFromWorldRotation(const Volume& v) {
  if (v.isPhantom()) return glm::dmat3(1.0);
  // Columns: the scanner's x, y, z of the patient's R, A, S axes.
  const glm::dmat3 scannerFromPatient(glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, -1),
                                      glm::dvec3(0, -1, 0));
  return scannerFromPatient * patientFromWorld(v);
}

AttenuationMap resolveAttenuation(const AttenuationMap& m, const DataUnits& u) {
  if (m.kind != AttenuationMap::Kind::kAuto) return m;
  AttenuationMap r = m;
  r.kind = AttenuationMap::Kind::kHounsfield;
  if (u.kind == UnitKind::kCtMapped) {
    r.valueScale = u.huPerValue;
    r.valueOffset = u.huOffset;
  } else if (u.kind == UnitKind::kScalar) {
    const double span = u.bodyP50 - u.background;
    if (u.bodyFraction > 0 && span > 1e-12 * std::max(1.0, std::abs(u.background)) &&
        std::isfinite(span)) {
      r.kind = AttenuationMap::Kind::kLinear;
      r.linearScalePerMm = m.muWaterPerMm / span;
      r.valueOffset = -u.background;
    }
  }
  return r;
}

std::string describe(const AttenuationMap& m) {
  const std::string u = m.valueScale == 1.0 && m.valueOffset == 0.0
                            ? std::string("v")
                            : strf("(%.4g v %+.4g)", m.valueScale, m.valueOffset);
  if (m.kind == AttenuationMap::Kind::kLinear)
    return strf("mu = %.4g/mm * %s", m.linearScalePerMm, u.c_str());
  return strf("mu = %.4g/mm * (1 + HU/1000), HU = %s", m.muWaterPerMm, u.c_str());
}

glm::dmat4 scannerFromWorld(const Volume& v, const ScannerGeometry& g, const DrrOptions& o) {
  const auto [lo, hi] = v.worldBounds();
  const glm::dvec3 place = o.volumeCentreMm.value_or(g.centreOfRotationMm());
  return glm::translate(glm::dmat4(1.0), place) * glm::dmat4(scannerFromWorldRotation(v)) *
         glm::translate(glm::dmat4(1.0), -0.5 * (lo + hi));
}

std::array<glm::dvec3, 2> scannerBounds(const Volume& v, const ScannerGeometry& g,
                                        const DrrOptions& o) {
  const glm::dmat4 toScanner = scannerFromWorld(v, g, o);
  const auto [lo, hi] = v.worldBounds();
  std::array<glm::dvec3, 2> box{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    const glm::dvec3 s(toScanner * glm::dvec4(corner, 1.0));
    box[0] = glm::min(box[0], s);
    box[1] = glm::max(box[1], s);
  }
  return box;
}

Result<ScannerGeometry> fitGeometryToVolume(const Volume& v, ScannerGeometry g, int widthPx) {
  const auto [lo, hi] = scannerBounds(v, g, DrrOptions{});
  const double radius = 0.5 * glm::length(hi - lo);
  const double zc = g.centreZOffMm;
  if (!(radius < zc) || widthPx < 1)
    return badInput("geometry",
                    "the volume does not fit between the source and the centre of "
                    "rotation; give a --geometry with a larger z_off");
  // The bounding sphere's shadow across the fan, at any gantry angle.
  const double half = g.sourceToDetectorMm * std::tan(std::asin(radius / zc)) +
                      std::abs(g.centreXOffMm) * g.sourceToDetectorMm / zc;
  g.detectorWidthMm = 2.0 * half;
  g.widthPx = widthPx;
  g.pixelPitchXMm = g.detectorWidthMm / widthPx;
  g = g.squareAtCentre();
  g.heightPx = std::max(1, static_cast<int>(std::ceil((hi.y - lo.y) / g.pixelPitchYMm)));
  g.scanLengthMm = g.heightPx * g.pixelPitchYMm;
  return g;
}

Result<DrrRenderer> DrrRenderer::create(const Volume& v, const ScannerGeometry& g,
                                        const DrrOptions& o) {
  if (v.empty()) return badInput("drr", "the volume is empty");
  if (!(o.stepVoxels > 0 && o.stepVoxels <= 16))
    return badUsage(strf("--step must be in (0, 16] voxels, not %g", o.stepVoxels));
  if (auto ok = g.validate("geometry"); !ok) return std::unexpected(ok.error());
  if (static_cast<double>(g.widthPx) * g.heightPx > double(1 << 28))
    return badUsage(
        strf("a %d × %d radiograph is too large; use --binning or a smaller "
             "detector",
             g.widthPx, g.heightPx));
  DrrRenderer r;
  r.geometry_ = g;
  r.options_ = o;
  r.dims_ = v.dims();
  r.mu_.resize(static_cast<std::size_t>(v.voxelCount()));
  // Map once, then track the box of μ > 0 so that rays skip the empty space around it.
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  const ValueScaling s = v.scaling();
  const AttenuationMap att = o.attenuation.kind == AttenuationMap::Kind::kAuto
                                 ? resolveAttenuation(o.attenuation, detectDataUnits(v))
                                 : o.attenuation;
  r.options_.attenuation = att;
  visitVoxels(v, [&](auto voxels) {
    for (std::int64_t k = 0, n = 0; k < r.dims_[2]; ++k)
      for (std::int64_t j = 0; j < r.dims_[1]; ++j)
        for (std::int64_t i = 0; i < r.dims_[0]; ++i, ++n) {
          // A non-finite voxel lies outside the data: no attenuation (README, "Volumes").
          const double value = s.apply(static_cast<double>(voxels[n]));
          const float mu = std::isfinite(value) ? static_cast<float>(att.muPerMm(value)) : 0.0f;
          r.mu_[n] = mu;
          if (mu > 0) {
            lo = glm::min(lo, glm::dvec3(i, j, k));
            hi = glm::max(hi, glm::dvec3(i, j, k));
          }
        }
  });
  // Interpolation spreads a voxel one cell; clamping at the edges fills the outer half cell.
  const glm::dvec3 cellLo(-0.5), cellHi = glm::dvec3(r.dims_[0], r.dims_[1], r.dims_[2]) - 0.5;
  r.boxLo_ = glm::max(lo - 1.0, cellLo);
  r.boxHi_ = glm::min(hi + 1.0, cellHi);
  r.voxelFromScanner_ = glm::inverse(scannerFromWorld(v, g, o) * v.worldFromVoxel());
  const glm::dvec3 sp = v.spacing();
  r.stepMm_ = o.stepVoxels * std::min({sp.x, sp.y, sp.z});
  return r;
}

double DrrRenderer::sample(const glm::dvec3& p) const {
  // Trilinear between voxel centres, clamped to the edge (constant over the outer half cell).
  double c[3];
  std::int64_t i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(p[a], 0.0, static_cast<double>(dims_[a] - 1));
    i0[a] = std::min(static_cast<std::int64_t>(c[a]), dims_[a] - 1);
    i1[a] = std::min(i0[a] + 1, dims_[a] - 1);
    f[a] = c[a] - static_cast<double>(i0[a]);
  }
  const std::int64_t nx = dims_[0], nxy = dims_[0] * dims_[1];
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<double>(mu_[i + nx * j + nxy * k]);
  };
  const double c00 = at(i0[0], i0[1], i0[2]) * (1 - f[0]) + at(i1[0], i0[1], i0[2]) * f[0];
  const double c10 = at(i0[0], i1[1], i0[2]) * (1 - f[0]) + at(i1[0], i1[1], i0[2]) * f[0];
  const double c01 = at(i0[0], i0[1], i1[2]) * (1 - f[0]) + at(i1[0], i0[1], i1[2]) * f[0];
  const double c11 = at(i0[0], i1[1], i1[2]) * (1 - f[0]) + at(i1[0], i1[1], i1[2]) * f[0];
  const double c0 = c00 * (1 - f[1]) + c10 * f[1];
  const double c1 = c01 * (1 - f[1]) + c11 * f[1];
  return c0 * (1 - f[2]) + c1 * f[2];
}

double DrrRenderer::lineIntegral(double thetaDeg, const glm::dvec2& pixel) const {
  const FanRay ray = backProject(geometry_, thetaDeg, pixel);
  const glm::dvec3 o(voxelFromScanner_ * glm::dvec4(ray.originMm, 1.0));
  const glm::dvec3 d(voxelFromScanner_ * glm::dvec4(ray.directionMm, 0.0));
  // From the source to the detector plane (P'_z = L_s), along a unit-length direction.
  const glm::dvec2 r = pixel - geometry_.principalPointPx();
  double t0 = 0.0;
  double t1 = std::hypot(r.x, geometry_.sourceToDetectorPx()) * geometry_.pixelPitchXMm;
  if (!clipToBox(o, d, boxLo_, boxHi_, t0, t1)) return 0.0;
  // Midpoint rule over equal steps no longer than stepMm_: exact for constant μ (Beer–Lambert
  // ∫μ ds with ds in mm, μ per mm).
  const double len = t1 - t0;
  const double n = std::max(1.0, std::ceil(len / stepMm_));
  const double h = len / n;
  double sum = 0.0;
  for (double k = 0; k < n; ++k) sum += sample(o + (t0 + (k + 0.5) * h) * d);
  return sum * h;
}

Image DrrRenderer::render(double thetaDeg) const {
  Image img(geometry_.widthPx, geometry_.heightPx, 1);
  parallelFor(img.height, options_.threads, [&](std::int64_t row) {
    const int y = static_cast<int>(row);
    for (int x = 0; x < img.width; ++x)
      img.at(x, y, 0) = static_cast<float>(lineIntegral(thetaDeg, {x + 0.5, y + 0.5}));
  });
  return img;
}

Result<RadiographMode> parseRadiographMode(const std::string& name) {
  if (name == "density") return RadiographMode::kDensity;
  if (name == "attenuation") return RadiographMode::kAttenuation;
  if (name == "transmission") return RadiographMode::kTransmission;
  if (name == "line-integral") return RadiographMode::kLineIntegral;
  return badUsage("--mode must be density, attenuation, transmission or line-integral, not \"" +
                  name + "\"");
}

Image radiographFromLineIntegral(const Image& li, RadiographMode mode, double scale) {
  Image out = li;
  for (float& p : out.pixels) {
    const double v = p;
    p = static_cast<float>(mode == RadiographMode::kAttenuation    ? -std::expm1(-v)
                           : mode == RadiographMode::kTransmission ? std::exp(-v)
                           : mode == RadiographMode::kDensity      ? v
                                                                   : v * scale);
  }
  return out;
}

namespace {

// A pixel's line integral from its value in a display mode.
double lineIntegralOf(double v, RadiographMode mode) {
  switch (mode) {
    case RadiographMode::kAttenuation:
      return -std::log1p(-std::min(v, 1.0 - 1e-12));
    case RadiographMode::kTransmission:
      return -std::log(std::max(v, 1e-300));
    case RadiographMode::kDensity:
    case RadiographMode::kLineIntegral:
      break;
  }
  return v;
}

// Air around a body is rarely empty: CT streaks, noise and the table give thin line integrals
// over much of the frame, and counted as the object they pull the window's low end into the
// air and leave the body white. Otsu's threshold on the line integrals splits them off when
// the two classes are far apart (the thin class's mean under kThinRatio of the thick one's)
// and the thick one has a mode of its own; a single body with a continuum of path lengths (a
// sphere's disc, a vessel tree) is not split.
void dropThinPixels(std::vector<float>& object, RadiographMode mode, RadiographWindow& w) {
  constexpr int kBins = 256;
  constexpr double kThinRatio = 0.15, kMinThick = 0.05, kValleyRatio = 2.0;
  std::vector<double> li(object.size());
  double top = 0;
  for (std::size_t i = 0; i < object.size(); ++i) {
    li[i] = lineIntegralOf(object[i], mode);
    if (std::isfinite(li[i])) top = std::max(top, li[i]);
  }
  if (!(top > 0)) return;
  std::vector<double> count(kBins, 0.0), sum(kBins, 0.0);
  for (const double l : li) {
    if (!std::isfinite(l)) continue;
    const int b = std::clamp(static_cast<int>(l / top * kBins), 0, kBins - 1);
    count[b] += 1;
    sum[b] += l;
  }
  // Otsu's split (bins [0, cutBin) thin), then the classes' mean line integrals.
  const int cutBin = static_cast<int>(otsuThreshold(count)) + 1;
  double n0 = 0, s0 = 0, n = 0, total = 0;
  for (int b = 0; b < kBins; ++b) {
    n += count[b];
    total += sum[b];
    if (b < cutBin) {
      n0 += count[b];
      s0 += sum[b];
    }
  }
  if (!(n0 > 0 && n0 < n)) return;
  const double lowMean = s0 / n0, highMean = (total - s0) / (n - n0);
  if (lowMean >= kThinRatio * highMean) return;
  // Two modes, not one long tail (a vessel map's thin rays fall off steadily): the thick
  // class's peak of the smoothed counts (looked for beyond the smoothing's reach of the thin
  // class) stands ≥ kValleyRatio above the valley before it.
  constexpr int kHalf = 4;
  const std::vector<double> smooth = boxSmoothed(count, kHalf);
  const int from = std::min(kBins - 1, cutBin + kHalf);
  const int peak =
      static_cast<int>(std::max_element(smooth.begin() + from, smooth.end()) - smooth.begin());
  const double valley =
      *std::min_element(smooth.begin() + std::max(0, cutBin - 8), smooth.begin() + peak + 1);
  if (!(smooth[peak] >= kValleyRatio * valley)) return;
  const double cut = cutBin * top / kBins;
  std::vector<float> thick;
  thick.reserve(object.size());
  for (std::size_t i = 0; i < object.size(); ++i)
    if (li[i] >= cut) thick.push_back(object[i]);
  if (static_cast<double>(thick.size()) < kMinThick * static_cast<double>(object.size())) return;
  w.bodyFraction = static_cast<double>(thick.size()) / static_cast<double>(object.size());
  object = std::move(thick);
}

}  // namespace

RadiographWindow defaultRadiographWindow(std::span<const Image* const> images,
                                         RadiographMode mode) {
  const double empty = mode == RadiographMode::kTransmission ? 1.0 : 0.0;
  std::vector<float> object;
  for (const Image* im : images) {
    const int colours = std::min(3, im->channels);  // alpha is not shown
    for (std::size_t i = 0; i < im->pixels.size(); ++i) {
      const float v = im->pixels[i];
      if (static_cast<int>(i % im->channels) < colours && std::isfinite(v) &&
          std::abs(v - empty) > 1e-6)
        object.push_back(v);
    }
  }
  RadiographWindow w;
  if (object.empty()) {
    w.degenerate = true;
    return w;
  }
  w.bodyFraction = 1.0;
  dropThinPixels(object, mode, w);
  auto at = [&](double q) {
    const auto it = object.begin() + static_cast<std::ptrdiff_t>(q * (object.size() - 1));
    std::nth_element(object.begin(), it, object.end());
    return static_cast<double>(*it);
  };
  w.lo = at(0.30);
  w.hi = at(0.998);
  if (!(w.hi - w.lo > 1e-3 * std::max(1.0, std::abs(w.hi)))) {
    w.degenerate = true;
    const double mid = 0.5 * (w.lo + w.hi);
    w.lo = mid - 0.5;
    w.hi = mid + 0.5;
  }
  return w;
}

Result<std::vector<double>> angleRange(double fromDeg, double toDeg, double stepDeg,
                                       int maxFrames) {
  if (!std::isfinite(fromDeg) || !std::isfinite(toDeg) || !std::isfinite(stepDeg) || stepDeg == 0 ||
      (toDeg - fromDeg) * stepDeg < 0)
    return badUsage(
        strf("--sequence %g:%g:%g: the step must be non-zero and go from FROM "
             "towards TO",
             fromDeg, toDeg, stepDeg));
  const double count = std::floor((toDeg - fromDeg) / stepDeg + 1e-9) + 1;
  if (count > maxFrames)
    return badUsage(strf("--sequence gives %.0f frames; at most %d", count, maxFrames));
  std::vector<double> angles;
  for (int i = 0; i < static_cast<int>(count); ++i) angles.push_back(fromDeg + i * stepDeg);
  return angles;
}

}  // namespace dc::xray
