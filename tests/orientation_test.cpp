// Real data looks right by default (issue 13, geometry): anatomical views of CThead, CT_AVM,
// spm152 and LIDC2 measured on MIP renderings, CThead's 1:1:2 shape from --spacing and from a
// protocol's "spacing", and the bad-input paths of --spacing, --view and "spacing".
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "study/run/render_view.h"
#include "study/run/volume_source.h"
#include "tests/run_command.h"
#include "volume/image.h"
#include "volume/patient_frame.h"
#include "volume/raycaster.h"

namespace dc {
namespace {

namespace fs = std::filesystem;
using namespace dc::volume;

const fs::path kVolumes = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes";

#define SKIP_WITHOUT_SHARED() \
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes

Volume load(const std::string& name, std::optional<glm::dvec3> spacing = {}) {
  auto v = study::cli::openSource((kVolumes / name).string(), spacing);
  EXPECT_TRUE(v) << v.error().str();
  return v ? std::move(*v) : Volume{};
}

// A grey MIP (value range → 0..1) of the volume from an anatomical view, sizePx square, with
// the camera fitted to the bounding sphere; the camera is returned for projecting points.
struct Rendered {
  Image image;
  Camera camera;
};
Rendered mip(const Volume& v, const std::string& name, const std::string& view, int sizePx = 128) {
  study::cli::RenderOptions o;
  o.source = name;
  o.view = view;
  o.mode = "mip";
  o.width = o.height = sizePx;
  o.step = 1.0;
  auto rv = study::cli::buildRenderView(o, v);
  EXPECT_TRUE(rv) << rv.error().str();
  const auto [lo, hi] = v.valueRange();
  rv->tf = TransferFunction({{lo, glm::dvec3(0.0)}, {hi, glm::dvec3(1.0)}}, {{lo, 1.0}, {hi, 1.0}});
  const RayCaster caster(v, rv->tf, 0);
  auto img = caster.render(rv->camera, rv->settings, {});
  EXPECT_TRUE(img) << img.error().str();
  return {img ? std::move(*img) : Image{}, rv->camera};
}

// The pixels brighter than `threshold` (of 1): their bounding box and per-row widths.
struct Mass {
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;
  std::vector<int> rowWidth;
  [[nodiscard]] int width() const { return x1 - x0 + 1; }
  [[nodiscard]] int height() const { return y1 - y0 + 1; }
  // Mean row width over the fraction [a, b) of the mass's rows, from its top.
  [[nodiscard]] double meanWidth(double a, double b) const {
    const int r0 = y0 + static_cast<int>(a * height()), r1 = y0 + static_cast<int>(b * height());
    double s = 0;
    for (int y = r0; y < r1; ++y) s += rowWidth[y];
    return r1 > r0 ? s / (r1 - r0) : 0.0;
  }
};
Mass massOf(const Image& img, float threshold) {
  Mass m;
  m.x0 = img.width, m.y0 = img.height;
  m.rowWidth.assign(img.height, 0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float l = img.at(x, y, 0);
      if (!(l > threshold)) continue;
      ++m.rowWidth[y];
      m.x0 = std::min(m.x0, x), m.x1 = std::max(m.x1, x);
      m.y0 = std::min(m.y0, y), m.y1 = std::max(m.y1, y);
    }
  return m;
}

// The world point at the centre of the volume's box moved by `ras` (patient mm).
glm::dvec3 patientPoint(const Volume& v, const glm::dvec3& ras) {
  const auto [lo, hi] = v.worldBounds();
  return 0.5 * (lo + hi) + glm::transpose(patientFromWorld(v)) * ras;
}

// The extent of the world box along the patient's axes (mm): R–L, A–P, S–I.
glm::dvec3 patientExtent(const Volume& v) {
  const auto [lo, hi] = v.worldBounds();
  return glm::abs(patientFromWorld(v) * (hi - lo));
}

std::string tmpPath(const std::string& name) {
  return (fs::temp_directory_path() / ("depthcue_orientation_" + name)).string();
}

// The mass's shape numbers a reader can check against the anatomy: where its bulk and its
// brightest parts sit between its top (0) and bottom (1), and how wide its top and bottom are.
struct Shape {
  Mass mass;
  double centroidY = 0;           // of the mass pixels, 0 top .. 1 bottom of the mass's box
  double brightCentroidY = 0;     // of the pixels above `bright`
  double topOverBottomWidth = 0;  // mean row width, top 15 % over bottom 15 % of its rows
};
Shape shapeOf(const Image& img, float threshold, float bright) {
  Shape s;
  s.mass = massOf(img, threshold);
  double sum = 0, n = 0, bsum = 0, bn = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float l = img.at(x, y, 0);
      if (l > threshold) sum += y, n += 1;
      if (l > bright) bsum += y, bn += 1;
    }
  const auto rel = [&](double y) { return (y - s.mass.y0) / std::max(1, s.mass.height()); };
  s.centroidY = n > 0 ? rel(sum / n) : -1;
  s.brightCentroidY = bn > 0 ? rel(bsum / bn) : -1;
  s.topOverBottomWidth = s.mass.meanWidth(0.0, 0.15) / std::max(1e-9, s.mass.meanWidth(0.85, 1.0));
  return s;
}

// Where the centre of the box's superior face and its patient-right face land in the image.
struct Landmarks {
  glm::dvec3 superior, inferior, right;
};
Landmarks landmarksOf(const Volume& v, const Camera& c) {
  const glm::dvec3 e = 0.5 * patientExtent(v);
  return {c.pixelFromWorld(patientPoint(v, {0, 0, e.z})),
          c.pixelFromWorld(patientPoint(v, {0, 0, -e.z})),
          c.pixelFromWorld(patientPoint(v, {e.x, 0, 0}))};
}

struct Case {
  const char* file;
  std::optional<glm::dvec3> spacing;
  const char* orientation;
};
// CThead and LIDC2 state no orientation: their slices' directions as README "Orientation" gives
// them; CT_AVM and spm152 carry NIfTI sforms.
const Case kCThead{"CThead", glm::dvec3(1, 1, 2), "LPI"};
const Case kAvm{"CT_AVM.nii.gz", {}, ""};
const Case kSpm{"spm152.nii.gz", {}, ""};
const Case kLidc{"LIDC2.vti", {}, "LAS"};

Volume open(const Case& c) {
  auto v = study::cli::openSource((kVolumes / c.file).string(), c.spacing, c.orientation);
  EXPECT_TRUE(v) << v.error().str();
  return v ? std::move(*v) : Volume{};
}

TEST(Orientation, ReadersSayWhetherTheFileOrientsThePatient) {
  // NIfTI sforms and a vtk.js direction orient the patient; raw slices, an NRRD without space
  // and a vtk.js identity do not (so the assumption applies to them).
  SKIP_WITHOUT_SHARED();
  EXPECT_TRUE(load("CT_AVM.nii.gz").patientOriented());
  EXPECT_TRUE(load("spm152.nii.gz").patientOriented());
  EXPECT_TRUE(load("headsq.vti").patientOriented());
  EXPECT_FALSE(load("CThead", glm::dvec3(1, 1, 2)).patientOriented());
  EXPECT_FALSE(load("tooth/tooth.nhdr").patientOriented());
  EXPECT_FALSE(load("LIDC2.vti").patientOriented());
  // spm152 is in MNI space: the anterior commissure, the world origin, lies inside the box.
  const auto [lo, hi] = load("spm152.nii.gz").worldBounds();
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(lo[a] < -60 && hi[a] > 60) << a;
}

TEST(Orientation, PatientLandmarksProjectWhereTheViewSays) {
  // The centre of the box's superior face projects above the image centre and the inferior
  // one below in the anterior and left views; the patient's right lands on the image's left in
  // the anterior view and on its right in the superior view.
  SKIP_WITHOUT_SHARED();
  for (const Case& c : {kCThead, kAvm, kSpm, kLidc}) {
    const Volume v = open(c);
    for (const char* view : {"anterior", "left"}) {
      const Rendered r = mip(v, c.file, view, 64);
      const Landmarks l = landmarksOf(v, r.camera);
      EXPECT_LT(l.superior.y, 24) << c.file << " " << view;
      EXPECT_GT(l.inferior.y, 40) << c.file << " " << view;
      if (std::string(view) == "anterior") {
        EXPECT_LT(l.right.x, 24) << c.file;
      }
    }
    const Rendered top = mip(v, c.file, "superior", 64);
    EXPECT_GT(landmarksOf(v, top.camera).right.x, 40) << c.file;
  }
}

TEST(Orientation, HeadsAreUprightInTheirViews) {
  // Anatomy, not just the box: a skull's vertex is a dome, so the top 15 % of a head CT's
  // rows are far narrower than the bottom 15 % (skull base, jaw, neck): CThead in the left view
  // (0.48; upside down 1.67), CT_AVM in the anterior view (0.46). The spm152 brain template
  // ends below in the narrow brainstem, so there the bottom is the narrow end (1.45; upside
  // down it would be 0.69).
  SKIP_WITHOUT_SHARED();
  const Shape ct = shapeOf(mip(open(kCThead), "CThead", "left").image, 0.2f, 0.7f);
  EXPECT_LT(ct.topOverBottomWidth, 0.75);
  const Shape avm = shapeOf(mip(open(kAvm), "CT_AVM", "anterior").image, 0.1f, 0.7f);
  EXPECT_LT(avm.topOverBottomWidth, 0.75);
  const Shape spm = shapeOf(mip(open(kSpm), "spm152", "left").image, 0.2f, 0.7f);
  EXPECT_GT(spm.topOverBottomWidth, 1.2);
  // Given no orientation, CThead's slices (numbered from the top of the head) come out upside
  // down: the note's assumption is a default, not a guess about this file.
  const Case assumed{"CThead", glm::dvec3(1, 1, 2), ""};
  EXPECT_GT(shapeOf(mip(open(assumed), "CThead", "left").image, 0.2f, 0.7f).topOverBottomWidth,
            1.3);
}

TEST(Orientation, TheChestStandsFacingTheViewer) {
  // LIDC2 (a chest CT on its table): from the front the chest is wider than it is deep from the
  // side (not lying on its side), its apex is the narrow top (0.66), and from above with
  // anterior up the table lies at the bottom, posterior (top/bottom width 0.39; the table at
  // the top without --orientation: 2.4).
  SKIP_WITHOUT_SHARED();
  const Volume v = open(kLidc);
  const Shape front = shapeOf(mip(v, "LIDC2", "anterior").image, 0.2f, 0.7f);
  const Shape side = shapeOf(mip(v, "LIDC2", "left").image, 0.2f, 0.7f);
  EXPECT_GT(front.mass.width(), 1.15 * side.mass.width());
  EXPECT_LT(front.topOverBottomWidth, 0.8);
  const Shape top = shapeOf(mip(v, "LIDC2", "superior").image, 0.2f, 0.7f);
  EXPECT_LT(top.topOverBottomWidth, 0.6);
}

TEST(Orientation, CTheadHasItsRealShapeWithSpacing) {
  // --spacing 1,1,2 gives CThead its 256 × 256 × 226 mm box, and so does its CThead.info with
  // no option; the rendered head is twice as tall for its width as with 1,1,1 (it was squashed
  // 2× in depth).
  SKIP_WITHOUT_SHARED();
  const Volume real = open(kCThead);
  const auto [lo, hi] = real.worldBounds();
  EXPECT_NEAR(glm::length(glm::abs(hi - lo) - glm::dvec3(256, 256, 226)), 0.0, 1e-6);
  const auto [ilo, ihi] = load("CThead").worldBounds();
  EXPECT_NEAR(glm::length(glm::abs(ihi - ilo) - glm::dvec3(256, 256, 226)), 0.0, 1e-6);
  const Case squashed{"CThead", glm::dvec3(1, 1, 1), "LPI"};
  const Shape a = shapeOf(mip(real, "CThead", "anterior").image, 0.2f, 0.7f);
  const Shape b = shapeOf(mip(open(squashed), "CThead", "anterior").image, 0.2f, 0.7f);
  const double aspect =
      (double(a.mass.height()) / a.mass.width()) / (double(b.mass.height()) / b.mass.width());
  EXPECT_NEAR(aspect, 2.0, 0.25);
}

CommandResult depthcue(const std::string& args) {
  return runCommand(std::string(DEPTHCUE_EXE) + " " + args);
}

// One line on stderr, exit 2, naming `what`.
void expectOneLineError(const CommandResult& r, const std::string& what, const std::string& cmd) {
  EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << cmd << ": " << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << cmd << ": " << r.err;
}

TEST(OrientationCli, SpacingAndViewAreCheckedOnEveryCommand) {
  // Absurd or malformed --spacing and unknown --view values are usage errors naming the option,
  // on render, view, xray drr and xray plan alike.
  const std::string out = " --out " + tmpPath("bad.png");
  const std::pair<std::string, std::string> cases[] = {
      {"render phantom:head:16 --spacing 0,1,1" + out, "--spacing"},
      {"render phantom:head:16 --spacing 1,1,1e9" + out, "--spacing"},
      {"render phantom:head:16 --spacing 1,1" + out, "--spacing"},
      {"render phantom:head:16 --view front" + out, "--view"},
      {"render phantom:head:16 --stereo anaglyph-dubois --view up" + out, "--view"},
      {"view phantom:head:16 --headless --view sideways", "--view"},
      {"view phantom:head:16 --headless --spacing 1,0,1", "--spacing"},
      {"view phantom:head:16 --headless --system xray --view anterior", "--view"},
      {"xray drr phantom:head:16 --spacing 1,nan,1" + out, "--spacing"},
      {"xray plan --theta 10 --volume phantom:head:16 --spacing 1,1,0", "--spacing"},
  };
  for (const auto& [args, what] : cases) expectOneLineError(depthcue(args), what, args);
}

TEST(OrientationCli, FilesWithoutOrientationSaySoOnce) {
  // CThead's raw slices state no orientation: render names the folder once on stderr and says
  // what it assumes; an oriented NIfTI file says nothing of the kind.
  SKIP_WITHOUT_SHARED();
  const std::string ct = (kVolumes / "CThead").string();
  auto r = depthcue("render '" + ct + "' --spacing 1,1,2 --width 32 --height 32 --out " +
                    tmpPath("note.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string note = ct + ": no patient orientation in the file; assuming axial slices";
  const auto at = r.err.find(note);
  EXPECT_NE(at, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(note, at + 1), std::string::npos) << r.err;
  auto n = depthcue("render '" + (kVolumes / "spm152.nii.gz").string() +
                    "' --width 32 --height 32 --out " + tmpPath("note2.png"));
  ASSERT_EQ(n.status, 0) << n.err;
  EXPECT_EQ(n.err.find("no patient orientation"), std::string::npos) << n.err;
}

TEST(OrientationCli, ProtocolSpacingGivesCTheadItsShape) {
  // A data set's "spacing" is what the study reads: study check reports CThead at 1 × 1 × 2 mm;
  // an absurd spacing is refused on its line with exit 2.
  SKIP_WITHOUT_SHARED();
  const auto protocol = [&](const std::string& spacing) {
    const std::string path = tmpPath("protocol.json");
    std::ofstream(path) << R"({"format": "depthcue-protocol", "version": 1, "name": "ct",
  "datasets": [{"id": "ct", "source": ")"
                        << (kVolumes / "CThead").string() << R"(",
    "spacing": )" << spacing
                        << R"(, "features": [{"id": "f", "unit": [0.5, 0.5, 0.5]}]}],
  "systems": [{"system": "volume", "dataset": "ct"}],
  "cues": ["stereo"], "trials": {"per_condition": 1, "practice_per_condition": 0}})";
    return path;
  };
  auto ok = depthcue("study check " + protocol("[1, 1, 2]"));
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("spacing 1 x 1 x 2 mm"), std::string::npos) << ok.out;
  auto bad = depthcue("study check " + protocol("[1, 1, 0]"));
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("protocol.json:3: "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("spacing"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace dc
