#include "xray/lodox_projection.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "volume/base/format.h"

namespace dc::xray {
namespace {

double radians(double deg) {
  return deg * std::numbers::pi / 180.0;
}

// R_y(a) acting on the x–z components: x' = cos·x + sin·z, z' = −sin·x + cos·z.
glm::dvec3 rotateY(const glm::dvec3& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
}

glm::dvec3 centrePx(const ScannerGeometry& g) {
  return g.pixelFromMm(g.centreOfRotationMm());
}

// One row of the x–z least-squares system: unit normal a and offset b with a·(x, z) = b.
struct Row {
  glm::dvec2 a;
  double b;
};

// The fan ray of view v as a line in the scanner's x–z plane (pixel units).
Row fanRayRow(const ScannerGeometry& g, const View& v) {
  const double rx = v.pixel.x - g.principalPointPx().x;
  const double ls = g.sourceToDetectorPx();
  // In the rotated frame the ray satisfies n·P' = 0 with n = (L_s, −r_x) (eq. 24).
  const double len = std::hypot(ls, rx);
  const glm::dvec3 n(ls / len, 0.0, -rx / len);
  // P' = C + R(−θ)(P − C)  ⇒  (R(−θ)ᵀ n)·P = (R(−θ)ᵀ n)·C − n·C, and R(−θ)ᵀ = R(θ).
  const glm::dvec3 a = rotateY(n, radians(v.thetaDeg));
  const glm::dvec3 c = centrePx(g);
  return {{a.x, a.z}, a.x * c.x + a.z * c.z - (n.x * c.x + n.z * c.z)};
}

// Least squares by Givens rotations (no squared condition number as in normal equations).
struct Solve2 {
  glm::dvec2 x;
  double condition;
};
Result<Solve2> leastSquares(std::span<const Row> rows) {
  double r00 = 0, r01 = 0, r11 = 0, d0 = 0, d1 = 0;
  for (const Row& row : rows) {
    double a0 = row.a.x, a1 = row.a.y, b = row.b;
    double h = std::hypot(r00, a0);
    if (h > 0) {
      double c = r00 / h, s = a0 / h;
      double t01 = c * r01 + s * a1, td0 = c * d0 + s * b;
      a1 = -s * r01 + c * a1;
      b = -s * d0 + c * b;
      r00 = h, r01 = t01, d0 = td0;
    }
    h = std::hypot(r11, a1);
    if (h > 0) {
      double c = r11 / h, s = a1 / h;
      double td1 = c * d1 + s * b;
      r11 = h, d1 = td1;
    }
  }
  // Singular values of the 2×2 triangle: σmax² + σmin² = ‖R‖²_F, σmax·σmin = |det R|.
  const double f = r00 * r00 + r01 * r01 + r11 * r11;
  const double det = std::abs(r00 * r11);
  const double smax2 = 0.5 * (f + std::sqrt(std::max(0.0, f * f - 4.0 * det * det)));
  const double condition = det > 0 ? smax2 / det : INFINITY;
  if (!(condition <= kMaxTriangulationCondition)) {
    return badInput("triangulate",
                    strf("the views are (nearly) parallel: condition number %.3g exceeds %.0e; "
                         "the stereo angle is too small to triangulate",
                         condition, kMaxTriangulationCondition));
  }
  const double z = d1 / r11;
  return Solve2{{(d0 - r01 * z) / r00, z}, condition};
}

}  // namespace

glm::dvec3 rotatedFromScannerPx(const ScannerGeometry& g, double thetaDeg,
                                const glm::dvec3& pointPx) {
  const glm::dvec3 c = centrePx(g);
  return c + rotateY(pointPx - c, -radians(thetaDeg));  // seed 004 eq. 24, the T·R·T part
}

glm::dvec3 scannerFromRotatedPx(const ScannerGeometry& g, double thetaDeg,
                                const glm::dvec3& rotatedPx) {
  const glm::dvec3 c = centrePx(g);
  return c + rotateY(rotatedPx - c, radians(thetaDeg));
}

Result<Projection> projectPoint(const ScannerGeometry& g, double thetaDeg,
                                const glm::dvec3& pointMm) {
  if (!std::isfinite(thetaDeg) || !std::isfinite(pointMm.x) || !std::isfinite(pointMm.y) ||
      !std::isfinite(pointMm.z))
    return badInput("project", "the angle and the point must be finite");
  const glm::dvec3 p = rotatedFromScannerPx(g, thetaDeg, g.pixelFromMm(pointMm));
  const double ls = g.sourceToDetectorPx();
  // Guard the perspective division: at or behind the source, or so near it that r_x overflows.
  if (!(p.z > 0) || !std::isfinite(ls * p.x / p.z)) {
    return badInput("project", strf("the point (%g, %g, %g) mm is at or behind the X-ray source at "
                                    "gantry angle %g° (depth %g px); it cannot be projected",
                                    pointMm.x, pointMm.y, pointMm.z, thetaDeg, p.z));
  }
  Projection out;
  out.rPx = {ls * p.x / p.z, p.y};  // seed 004 eq. 24 (fan) and eq. 25 (parallel scan)
  out.pixel = g.principalPointPx() + out.rPx;
  out.depthPx = p.z;
  // The detector's edges belong to it, with a rounding margin for points back-projected there.
  constexpr double kEdgePx = 1e-7;
  out.inImage = out.pixel.x >= -kEdgePx && out.pixel.x <= g.widthPx + kEdgePx &&
                out.pixel.y >= -kEdgePx && out.pixel.y <= g.heightPx + kEdgePx;
  return out;
}

FanRay backProject(const ScannerGeometry& g, double thetaDeg, const glm::dvec2& pixel) {
  const glm::dvec2 r = pixel - g.principalPointPx();
  const glm::dvec3 sourcePx = scannerFromRotatedPx(g, thetaDeg, {0.0, r.y, 0.0});
  // x and z share one pitch, so the direction is the same in pixels and millimetres.
  const glm::dvec3 dir = rotateY(glm::dvec3(r.x, 0.0, g.sourceToDetectorPx()), radians(thetaDeg));
  return {g.mmFromPixel(sourcePx), glm::normalize(dir)};
}

Result<Triangulation> triangulate(const ScannerGeometry& g, std::span<const View> views) {
  if (views.size() < 2) return badInput("triangulate", "at least two views are needed");
  double lo = INFINITY, hi = -INFINITY;
  for (const View& v : views) {
    if (!std::isfinite(v.thetaDeg) || !std::isfinite(v.pixel.x) || !std::isfinite(v.pixel.y))
      return badInput("triangulate", "view angles and positions must be finite");
    lo = std::min(lo, v.thetaDeg);
    hi = std::max(hi, v.thetaDeg);
  }
  if (hi - lo < 1e-9) {
    return badInput("triangulate",
                    strf("all views share the gantry angle %g°: their fan rays meet only at "
                         "the source (a singular pair); a stereo pair needs two angles",
                         lo));
  }
  std::vector<Row> rows;
  for (const View& v : views) rows.push_back(fanRayRow(g, v));
  auto solved = leastSquares(rows);
  if (!solved) return std::unexpected(solved.error());

  const double cy = g.principalPointPx().y;
  double ySum = 0;
  for (const View& v : views) ySum += v.pixel.y - cy;
  const double y = ySum / views.size();  // seed 004 eq. 25: r_y = P'_y = P_y
  Triangulation t;
  t.pointPx = {solved->x.x, y, solved->x.y};
  t.pointMm = g.mmFromPixel(t.pointPx);
  t.conditionNumber = solved->condition;
  double sxz = 0, sy = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const glm::dvec3 p = rotatedFromScannerPx(g, views[i].thetaDeg, t.pointPx);
    if (!(p.z > 0)) {
      return badInput("triangulate",
                      strf("the rays meet at or behind the source of the view at %g°: the "
                           "image positions do not belong to one point in front of the source",
                           views[i].thetaDeg));
    }
    const double d = glm::dot(rows[i].a, glm::dvec2(t.pointPx.x, t.pointPx.z)) - rows[i].b;
    const double e = views[i].pixel.y - cy - y;
    sxz += d * d;
    sy += e * e;
  }
  const double n = static_cast<double>(views.size());
  t.residualXzPx = std::sqrt(sxz / n);
  t.residualYPx = std::sqrt(sy / n);
  t.residualPx = std::sqrt((sxz + sy) / (2 * n));
  return t;
}

Result<PairProjection> projectToPair(const ScannerGeometry& g, double leftThetaDeg,
                                     double rightThetaDeg, const glm::dvec3& pointMm) {
  auto l = projectPoint(g, leftThetaDeg, pointMm);
  if (!l) return std::unexpected(l.error());
  auto r = projectPoint(g, rightThetaDeg, pointMm);
  if (!r) return std::unexpected(r.error());
  return PairProjection{{*l, *r}, r->pixel.x - l->pixel.x};
}

}  // namespace dc::xray
