// Issue 13's gallery: every real volume in ../shared/data/volumes and the head phantom in the
// default DVR, MIP, MinIP and additive renderings and the default radiograph pair, each held
// to measurable criteria, and all of them on one labelled contact sheet
// (TMPDIR/depthcue_gallery/contact_sheet.png).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/run/render_view.h"
#include "viewer/screen_text.h"
#include "volume/data_units.h"
#include "volume/image.h"
#include "volume/patient_frame.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"
#include "volume/tf_fit.h"
#include "volume/volume_io.h"
#include "xray/drr.h"
#include "xray/lodox_projection.h"

namespace dc {
namespace {

namespace fs = std::filesystem;
using namespace dc::volume;

const fs::path kVolumes = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes";
constexpr int kSize = 128;
// A bead's mean in the default radiograph stands this far (display units, 0..1) above the
// mean of the ring around it.
constexpr double kMinBeadContrast = 0.18;  // measured 0.23..0.30 at 128 px
// A radiograph's body: line integrals of at least 0.2 (10 mm of water at 0.02 /mm); at most
// this share of it may be shown white (above 95 % of the window).
constexpr double kThickLineIntegral = 0.2, kMaxWhiteFraction = 0.2;

struct Entry {
  std::string label, source;
  LoadOptions load;
  std::string orientation = {};  // --orientation for a file that states none
};

std::vector<Entry> entries() {
  // CThead's 1:1:2 voxel shape comes from its CThead.info, as with no option.
  // CThead's slices run from the top of the head, LIDC2's rows from posterior (README
  // "Orientation"): their files say neither, so the gallery gives them as a user would; so too
  // headsq, whose vtk.js direction is a 30° turn about z with no patient meaning (its rows
  // run from posterior and its slices from the top: the face shows in the anterior DVR).
  return {{"CThead", (kVolumes / "CThead").string(), {}, "LPI"},
          {"CT_AVM", (kVolumes / "CT_AVM.nii.gz").string(), {}},
          {"LIDC2", (kVolumes / "LIDC2.vti").string(), {}, "LAS"},
          {"headsq", (kVolumes / "headsq.vti").string(), {}, "LAI"},
          {"spm152", (kVolumes / "spm152.nii.gz").string(), {}},
          {"spmMotor", (kVolumes / "spmMotor.nii.gz").string(), {}},
          {"PET", (kVolumes / "spm12_OldNorm" / "PET.nii").string(), {}},
          {"T1", (kVolumes / "spm12_OldNorm" / "T1.nii").string(), {}},
          {"Transm", (kVolumes / "spm12_OldNorm" / "Transm.nii").string(), {}},
          {"tooth", (kVolumes / "tooth" / "tooth.nhdr").string(), {}},
          {"phantom", "phantom:head:96", {}}};
}

// The brightest channel of each pixel.
std::vector<float> levels(const Image& im) {
  std::vector<float> out(static_cast<std::size_t>(im.width) * im.height);
  for (std::size_t i = 0; i < out.size(); ++i) {
    float m = 0;
    for (int c = 0; c < std::min(3, im.channels); ++c)
      m = std::max(m, im.pixels[i * im.channels + c]);
    out[i] = m;
  }
  return out;
}

struct Measure {
  double objectFraction = 0;  // of the frame
  double midFraction = 0;     // of the object's pixels, between 5 % and 95 % of the range
};

// The object is where `inObject` holds; its pixels' levels are judged.
Measure measure(const std::vector<float>& level, const std::vector<bool>& inObject) {
  Measure m;
  std::size_t object = 0, mid = 0;
  for (std::size_t i = 0; i < level.size(); ++i) {
    if (!inObject[i]) continue;
    ++object;
    if (level[i] >= 0.05f && level[i] <= 0.95f) ++mid;
  }
  m.objectFraction = static_cast<double>(object) / static_cast<double>(level.size());
  m.midFraction = object ? static_cast<double>(mid) / static_cast<double>(object) : 0.0;
  return m;
}

Image toRgb(const Image& grey) {
  Image out(grey.width, grey.height, 3);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) out.pixels[i * 3 + c] = grey.pixels[i];
  return out;
}

// The sheet: one row per volume, one column per image, each tile labelled.
class Sheet {
 public:
  static constexpr int kColumns = 6, kLabelPx = 10;
  explicit Sheet(int rows) : image_(kColumns * kSize, rows * (kSize + kLabelPx), 3, 0.0f) {}
  void put(int row, int column, const Image& tile, const std::string& label) {
    const int x0 = column * kSize, y0 = row * (kSize + kLabelPx);
    // Fitted into the square tile by nearest-neighbour scaling, aspect kept.
    const double s =
        std::min(static_cast<double>(kSize) / tile.width, static_cast<double>(kSize) / tile.height);
    const int w = static_cast<int>(tile.width * s), h = static_cast<int>(tile.height * s);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int sx = std::min(tile.width - 1, static_cast<int>(x / s));
        const int sy = std::min(tile.height - 1, static_cast<int>(y / s));
        for (int c = 0; c < 3; ++c)
          image_.at(x0 + (kSize - w) / 2 + x, y0 + kLabelPx + (kSize - h) / 2 + y, c) =
              std::clamp(tile.at(sx, sy, std::min(c, tile.channels - 1)), 0.0f, 1.0f);
      }
    viewer::drawText(image_, x0 + 2, y0 + 1, label, 1, glm::vec3(1.0f, 0.9f, 0.3f));
  }
  [[nodiscard]] const Image& image() const { return image_; }

 private:
  Image image_;
};

// Mean windowed radiograph value in the disc of radius r about c, and in the ring 2r..3r.
double beadContrast(const Image& shown, glm::dvec2 c, double r) {
  double in = 0, ring = 0;
  int nIn = 0, nRing = 0;
  for (int y = 0; y < shown.height; ++y)
    for (int x = 0; x < shown.width; ++x) {
      const double d = glm::length(glm::dvec2(x + 0.5, y + 0.5) - c);
      const double v = shown.at(x, y, 0);
      if (d <= r) {
        in += v;
        ++nIn;
      } else if (d >= 2 * r && d <= 3 * r) {
        ring += v;
        ++nRing;
      }
    }
  return nIn && nRing ? in / nIn - ring / nRing : 0.0;
}

TEST(Gallery, DefaultRenderingsAndRadiographsOfEveryVolumeShowTheirStructure) {
  // Every volume's default DVR, MIP, MinIP, additive image and radiograph pair: ≥ 15 % of the
  // object's pixels between 5 % and 95 % of the range, the object 3..97 % of the frame, at most
  // kMaxWhiteFraction of a radiograph's body white, and the phantom's beads at least
  // kMinBeadContrast above their surroundings in the radiographs.
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes;
  const auto list = entries();
  Sheet sheet(static_cast<int>(list.size()));
  const char* modeNames[] = {"dvr", "mip", "minip", "additive"};
  for (std::size_t row = 0; row < list.size(); ++row) {
    const Entry& e = list[row];
    SCOPED_TRACE(e.label);
    auto vol = openVolume(e.source, e.load);
    if (vol && !e.orientation.empty()) {
      const auto axes = parseVoxelOrientation(e.orientation, "--orientation");
      ASSERT_TRUE(axes) << axes.error().str();
      setVoxelOrientation(*vol, *axes);
    }
    ASSERT_TRUE(vol) << vol.error().str();
    const DataUnits units = detectDataUnits(*vol);
    std::printf("[gallery] %s: %s\n", e.label.c_str(), describe(units).c_str());
    auto body = bodyOnly(*vol, units);
    ASSERT_TRUE(body);
    for (int m = 0; m < 4; ++m) {
      study::cli::RenderOptions o;
      o.source = e.source;
      o.width = o.height = kSize;
      o.mode = modeNames[m];
      o.threads = 2;
      auto view = study::cli::buildRenderView(o, *vol);
      ASSERT_TRUE(view) << view.error().str();
      const Volume& source = view->settings.mode == CompositeMode::kMinip ? *body : *vol;
      const RayCaster caster(source, view->tf, o.threads);
      auto image = caster.render(view->camera, view->settings);
      ASSERT_TRUE(image) << image.error().str();
      if (view->settings.mode == CompositeMode::kAdditive) autoExposure(*image);
      // The object: pixels with anything on them (the background is black).
      const auto lv = levels(*image);
      std::vector<bool> object(lv.size());
      for (std::size_t i = 0; i < lv.size(); ++i) object[i] = lv[i] > 1.0f / 255.0f;
      const Measure ms = measure(lv, object);
      std::printf("[gallery] %s %s: object %.0f %% of the frame, %.0f %% of it mid-range\n",
                  e.label.c_str(), modeNames[m], 100 * ms.objectFraction, 100 * ms.midFraction);
      EXPECT_GE(ms.objectFraction, 0.03) << modeNames[m];
      EXPECT_LE(ms.objectFraction, 0.97) << modeNames[m];
      EXPECT_GE(ms.midFraction, 0.15) << modeNames[m];
      sheet.put(static_cast<int>(row), m, *image, e.label + " " + modeNames[m]);
    }
    // The default radiograph pair: a fitted detector, auto attenuation, the default window.
    auto g = xray::fitGeometryToVolume(*vol, xray::ScannerGeometry::statscan(), kSize);
    ASSERT_TRUE(g) << g.error().str();
    const xray::DrrOptions opts;
    auto drr = xray::DrrRenderer::create(*vol, *g, opts);
    ASSERT_TRUE(drr) << drr.error().str();
    const double thetas[2] = {0.0, 6.0};
    Image shots[2], integrals[2];
    for (int k = 0; k < 2; ++k) {
      integrals[k] = drr->render(thetas[k]);
      shots[k] = xray::radiographFromLineIntegral(integrals[k], xray::RadiographMode::kDensity);
    }
    const Image* both[] = {&shots[0], &shots[1]};
    const auto win = xray::defaultRadiographWindow(both, xray::RadiographMode::kDensity);
    EXPECT_FALSE(win.degenerate);
    for (int k = 0; k < 2; ++k) {
      Image shown = shots[k];
      // The object: rays through at least kThickLineIntegral (10 mm of water), so that the
      // thin streaks and noise in the air around a CT do not count as the body.
      std::vector<bool> object(shown.pixels.size());
      std::size_t thick = 0, white = 0;
      for (std::size_t i = 0; i < shown.pixels.size(); ++i) {
        object[i] = integrals[k].pixels[i] >= kThickLineIntegral;
        shown.pixels[i] = static_cast<float>(
            std::clamp((shown.pixels[i] - win.lo) / (win.hi - win.lo), 0.0, 1.0));
        thick += object[i] ? 1 : 0;
        white += object[i] && shown.pixels[i] > 0.95f ? 1 : 0;
      }
      const Measure ms = measure(shown.pixels, object);
      const double whiteFraction = thick ? static_cast<double>(white) / thick : 0.0;
      std::printf(
          "[gallery] %s radiograph %g deg: object %.0f %% of the frame, %.0f %% mid, %.0f %% "
          "white\n",
          e.label.c_str(), thetas[k], 100 * ms.objectFraction, 100 * ms.midFraction,
          100 * whiteFraction);
      EXPECT_GE(ms.objectFraction, 0.03);
      EXPECT_LE(ms.objectFraction, 0.97);
      EXPECT_GE(ms.midFraction, 0.15);
      EXPECT_LE(whiteFraction, kMaxWhiteFraction);
      if (e.source.starts_with("phantom:")) {
        auto ph = makeHeadPhantom(vol->dims());
        ASSERT_TRUE(ph);
        const glm::dmat4 scannerFromWorld = xray::scannerFromWorld(*vol, *g, opts);
        const double extentMm = (vol->worldBounds()[1] - vol->worldBounds()[0]).x;
        for (std::size_t b = 0; b < ph->featuresUnit.size(); ++b) {
          const glm::dvec3 world(vol->worldFromVoxel() *
                                 glm::dvec4(vol->voxelFromUnit(ph->featuresUnit[b]), 1.0));
          const glm::dvec3 scanner(scannerFromWorld * glm::dvec4(world, 1.0));
          auto p = xray::projectPoint(*g, thetas[k], scanner);
          ASSERT_TRUE(p);
          auto edge = xray::projectPoint(
              *g, thetas[k], scanner + glm::dvec3(ph->featureRadiiUnit[b] * extentMm, 0, 0));
          ASSERT_TRUE(edge);
          const double rPx = std::max(1.0, glm::length(edge->pixel - p->pixel));
          const double c = beadContrast(shown, p->pixel, rPx);
          std::printf("[gallery] phantom bead %zu at %g deg: contrast %.2f (r %.1f px)\n", b,
                      thetas[k], c, rPx);
          EXPECT_GE(c, kMinBeadContrast) << "bead " << b;
        }
      }
      sheet.put(static_cast<int>(row), 4 + k, toRgb(shown),
                e.label + (k == 0 ? " xray L" : " xray R"));
    }
  }
  const fs::path dir = fs::temp_directory_path() / "depthcue_gallery";
  fs::create_directories(dir);
  const fs::path file = dir / "contact_sheet.png";
  auto w = writeImage(file.string(), sheet.image(), PixelDepth::kU8);
  ASSERT_TRUE(w) << w.error().str();
  std::printf("[gallery] contact sheet: %s\n", file.string().c_str());
}

}  // namespace
}  // namespace dc
