// Radiographs synthesised from a volume in the LODOX geometry (digitally reconstructed
// radiographs): Beer–Lambert line integrals along each fan ray.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/image.h"
#include "volume/volume.h"
#include "xray/scanner_geometry.h"

namespace dc::volume {
struct DataUnits;
}

namespace dc::xray {

// How a volume's scaled values become linear attenuation μ (per mm), clamped at ≥ 0, after
// u = valueScale·value + valueOffset:
//   kHounsfield: μ = μ_water·(1 + u/1000)  (CT numbers; air −1000 → 0, water 0 → μ_water)
//   kLinear:     μ = scale·u               (values proportional to attenuation)
//   kAuto:       from the data's units (resolveAttenuation); unresolved it acts as kHounsfield.
// μ_water = 0.02 /mm is water at a 60 keV effective energy (0.206 /cm); all are configurable.
struct AttenuationMap {
  enum class Kind { kAuto, kHounsfield, kLinear };
  Kind kind = Kind::kAuto;
  double muWaterPerMm = 0.02;
  double linearScalePerMm = 1e-3;
  double valueScale = 1.0, valueOffset = 0.0;
  [[nodiscard]] double muPerMm(double value) const;
};
// "auto[:MU_WATER]", "hu[:MU_WATER]" or "linear[:SCALE]"; `option` names the setting in errors.
[[nodiscard]] Result<AttenuationMap> parseAttenuation(const std::string& spec,
                                                      const std::string& option = "--attenuation");
// kAuto made concrete: CT in HU as it is, CT in other units through its map to HU, other data
// linear with the background at 0 and the body's median at μ_water; data with no body above
// its background (a constant volume) is taken as HU. Other kinds are returned unchanged.
[[nodiscard]] AttenuationMap resolveAttenuation(const AttenuationMap& m,
                                                const volume::DataUnits& u);
// One line saying what the map does ("mu = 0.02/mm (1 + HU/1000), HU = 1.02 v - 1027").
[[nodiscard]] std::string describe(const AttenuationMap& m);

struct DrrOptions {
  double stepVoxels = 0.5;  // sample spacing along a ray, in units of the smallest voxel side
  AttenuationMap attenuation;
  // Where the volume's world-box centre sits in the scanner frame (mm); default: the centre
  // of rotation, so that it stays in view as the gantry turns. Axes are kept (a translation).
  std::optional<glm::dvec3> volumeCentreMm;
  int threads = 0;  // 0: std::thread::hardware_concurrency()
};

// How a volume's axes lie in the scanner frame. A patient (a file, its orientation stated or
// assumed, volume/patient_frame.h) lies for an antero-posterior view at θ = 0: the beam from
// anterior to posterior (+z posterior), superior at the top of the image (−y: rows count
// down the scan), the patient's right on the image's left (−x), the gantry turning about the
// long axis. A built-in phantom keeps its own axes.
[[nodiscard]] glm::dmat3 scannerFromWorldRotation(const volume::Volume& v);

// Volume world coordinates (mm) to the scanner frame (mm) for these options.
[[nodiscard]] glm::dmat4 scannerFromWorld(const volume::Volume& v, const ScannerGeometry& g,
                                          const DrrOptions& o);
// The volume's world box in the scanner frame (the box of its transformed corners).
[[nodiscard]] std::array<glm::dvec3, 2> scannerBounds(const volume::Volume& v,
                                                      const ScannerGeometry& g,
                                                      const DrrOptions& o);

// A detector just covering a volume centred on the centre of rotation at every gantry angle,
// with the base geometry's distances, widthPx columns across the fan and a scan step that
// makes pixels square in the object plane through the centre of rotation (squareAtCentre).
[[nodiscard]] Result<ScannerGeometry> fitGeometryToVolume(const volume::Volume& v,
                                                          ScannerGeometry base, int widthPx);

// Holds the attenuation grid so that a sequence of angles maps the volume once.
class DrrRenderer {
 public:
  [[nodiscard]] static Result<DrrRenderer> create(const volume::Volume& v, const ScannerGeometry& g,
                                                  const DrrOptions& o);
  // One channel: ∫μ ds along each pixel's ray through the pixel centre (dimensionless).
  [[nodiscard]] volume::Image render(double thetaDeg) const;
  [[nodiscard]] double lineIntegral(double thetaDeg, const glm::dvec2& pixel) const;
  [[nodiscard]] const ScannerGeometry& geometry() const { return geometry_; }
  [[nodiscard]] std::size_t workingBytes() const { return mu_.size() * sizeof(float); }

 private:
  ScannerGeometry geometry_;
  DrrOptions options_;
  volume::Dims dims_{};
  std::vector<float> mu_;          // μ per mm at each voxel, x fastest
  glm::dmat4 voxelFromScanner_{};  // scanner mm → voxel index coordinates
  glm::dvec3 boxLo_{}, boxHi_{};   // voxel-space box that holds every μ > 0 (after interpolation)
  double stepMm_ = 0;
  [[nodiscard]] double sample(const glm::dvec3& voxel) const;
};

// How a line-integral image becomes a displayable radiograph in [0, 1].
enum class RadiographMode {
  kDensity,       // ∫μ through the display window: the log of the detector's signal, as a
                  // digital radiograph (or film's optical density) shows it; dense matter bright
  kAttenuation,   // 1 − exp(−∫μ): dense matter bright, but a thick body crowds near 1
  kTransmission,  // exp(−∫μ): the detector's signal I/I0
  kLineIntegral,  // ∫μ·scale, clamped by the writer for integer files
};
[[nodiscard]] Result<RadiographMode> parseRadiographMode(const std::string& name);
[[nodiscard]] volume::Image radiographFromLineIntegral(const volume::Image& lineIntegral,
                                                       RadiographMode mode, double scale = 1.0);

// The default display window of radiographs in `mode`: percentiles 30 and 99.8 of the object's
// pixels (those an empty ray does not give: > 0, or < 1 for transmission), the same for every
// image. A thick object's pixels crowd below its densest values (1 − e^−L saturates), so the
// window starts inside that crowd: its outer rim goes dark and what lies within it (bone,
// beads) keeps its contrast. Blank images give 0..1. `degenerate` is set when the object's
// pixels span less than 1e-3 (or no pixel shows the object): one contrast-free grey.
// The object's pixels are those of the body: where thin rays through the air around it (CT
// streaks, noise, a table) make a class of their own, far thinner than the body's, they are
// left out (Otsu's split of the line integrals); `bodyFraction` is the share of the non-empty
// pixels kept (1 when nothing was left out).
struct RadiographWindow {
  double lo = 0.0, hi = 1.0;
  bool degenerate = false;
  double bodyFraction = 0.0;
};
[[nodiscard]] RadiographWindow defaultRadiographWindow(std::span<const volume::Image* const> images,
                                                       RadiographMode mode);

// Angles from..to (inclusive within rounding) in steps of step; refuses step 0 or the wrong
// sign and more than maxFrames frames.
[[nodiscard]] Result<std::vector<double>> angleRange(double fromDeg, double toDeg, double stepDeg,
                                                     int maxFrames = 3600);

}  // namespace dc::xray
