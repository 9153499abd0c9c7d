// The X-ray scene in `depthcue view --system xray`: radiographs of a volume or a sequence from
// files in every output mode, the cursor moved by scripted input and confirmed as markers that
// `xray project` puts on the same pixels, sequence markers triangulated through the LODOX model,
// a real window under Xvfb, and the refusals. What a scene holds (frames, angles, the planned
// pair) is read from the markers `depthcue view` prints and from makeXrayView's result.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/run/view_xray.h"
#include "tests/run_command.h"
#include "viewer/stereo_options.h"
#include "volume/image.h"

namespace dc {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

const std::string kExe = DEPTHCUE_EXE;
const std::string kGeometry =
    std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/geometry/head_phantom.json";
// 800 × 320 px radiographs of a 64 mm head at the centre of rotation.
const std::string kXview =
    kExe + " view phantom:head:64 --system xray --headless --geometry " + kGeometry + " ";

fs::path tempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '{') out.push_back(nlohmann::json::parse(line));
  return out;
}

// A script that confirms the cursor where it starts (the volume's centre, or the centre of
// rotation) on the first frame: the marker's line names the gantry angles of the frame shown.
std::string confirmAtStart(const fs::path& dir) {
  std::ofstream(dir / "enter.txt") << "0 key enter\n";
  return " --input " + (dir / "enter.txt").string();
}

// The one marker line a run printed.
nlohmann::json onlyMarker(const CommandResult& r) {
  auto markers = jsonLines(r.out);
  EXPECT_EQ(markers.size(), 1u) << r.out << r.err;
  return markers.empty() ? nlohmann::json::object() : markers[0];
}

// The scene `depthcue view --system xray` builds for a request, with a fresh source cache.
Result<study::XrayView> viewFor(const study::XrayViewRequest& r) {
  study::XraySourceCache cache;
  return study::makeXrayView(r, cache);
}

// `xray project` of a scanner point at a gantry angle: its pixel.
std::array<double, 2> projectPx(const nlohmann::json& scannerMm, double theta) {
  char point[160];
  std::snprintf(point, sizeof point, "%.9f,%.9f,%.9f", scannerMm[0].get<double>(),
                scannerMm[1].get<double>(), scannerMm[2].get<double>());
  auto r = runCommand(kExe + " xray project --geometry " + kGeometry + " --theta " +
                      std::to_string(theta) + " --point " + point);
  EXPECT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  return {j["pixel"][0].get<double>(), j["pixel"][1].get<double>()};
}

double meanLuminance(const Image& im) {
  double s = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) s += im.at(x, y, 0) + im.at(x, y, 1) + im.at(x, y, 2);
  return s / (3.0 * im.width * im.height);
}

// Every composed output mode shows the pair at its layout's size, and not blank.
TEST(XrayViewCli, EveryOutputModeShowsThePair) {
  const fs::path dir = tempDir("depthcue_xview_modes");
  struct Case {
    std::string mode;
    int w, h;
  };
  for (const Case& c : std::vector<Case>{{"side-by-side", 1600, 320},
                                         {"top-bottom", 800, 640},
                                         {"anaglyph-dubois", 800, 320},
                                         {"anaglyph-grey", 800, 320},
                                         {"row-interlaced", 800, 320},
                                         {"checkerboard", 800, 320},
                                         {"mono-left", 800, 320}}) {
    const fs::path shot = dir / (c.mode + ".png");
    auto r = runCommand(kXview + "--mode " + c.mode + " --screenshot " + shot.string() +
                        confirmAtStart(dir));
    ASSERT_EQ(r.status, 0) << c.mode << ": " << r.err;
    // The default pair: the left image at 0°, the right at 0° + 4°.
    const auto m = onlyMarker(r);
    ASSERT_TRUE(m.contains("left") && m.contains("right")) << c.mode << ": " << m.dump();
    EXPECT_NEAR(m["left"]["theta_deg"].get<double>(), 0.0, 1e-9) << c.mode;
    EXPECT_NEAR(m["right"]["theta_deg"].get<double>(), 4.0, 1e-9) << c.mode;
    auto im = readImage(shot.string());
    ASSERT_TRUE(im) << im.error().str();
    EXPECT_EQ(im->width, c.w) << c.mode;
    EXPECT_EQ(im->height, c.h) << c.mode;
    // 0.018 with the default window (percentiles 30..99.8 leave the object's rim dark); a
    // missing pair would be black but for the cursor.
    EXPECT_GT(meanLuminance(*im), 0.01) << c.mode << ": the radiographs are missing";
  }
}

// Scripted mouse, keys and click: the confirmed marker lies on the clicked pixel's fan ray,
// `xray project` puts it on the same pixels of both images, and depth keys change only the
// right image's position (the disparity).
TEST(XrayViewCli, ConfirmedMarkersProjectWhereTheyAreDrawn) {
  const fs::path dir = tempDir("depthcue_xview_cursor");
  std::ofstream(dir / "in.txt") << "# a click, then the same pixel 20 mm deeper\n"
                                   "0 move 300.5 150.5\n"
                                   "1 click\n"
                                   "2 key up\n2 key up\n2 key pageup\n2 scroll 7\n"
                                   "3 key enter\n";
  auto r = runCommand(kXview + "--mode anaglyph-dubois --quit-after 5 --input " +
                      (dir / "in.txt").string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto markers = jsonLines(r.out);
  ASSERT_EQ(markers.size(), 2u) << r.out;
  for (const auto& m : markers) {
    EXPECT_NEAR(m["left"]["pixel"][0].get<double>(), 300.5, 1e-3);
    EXPECT_NEAR(m["left"]["pixel"][1].get<double>(), 150.5, 1e-3);
    for (const char* eye : {"left", "right"}) {
      const auto px = projectPx(m["scanner_mm"], m[eye]["theta_deg"].get<double>());
      EXPECT_NEAR(px[0], m[eye]["pixel"][0].get<double>(), 1e-3) << eye;
      EXPECT_NEAR(px[1], m[eye]["pixel"][1].get<double>(), 1e-3) << eye;
    }
  }
  // 2 + 2 + 2 + 2·7 = 20 mm along the left image's ray.
  double moved = 0;
  for (int i = 0; i < 3; ++i) {
    const double d =
        markers[1]["scanner_mm"][i].get<double>() - markers[0]["scanner_mm"][i].get<double>();
    moved += d * d;
  }
  EXPECT_NEAR(std::sqrt(moved), 20.0, 1e-4);
  const double shift =
      markers[1]["right"]["pixel"][0].get<double>() - markers[0]["right"]["pixel"][0].get<double>();
  EXPECT_GT(std::abs(shift), 0.5) << "depth must show as disparity";
  EXPECT_NEAR(markers[1]["right"]["pixel"][1].get<double>(),
              markers[0]["right"]["pixel"][1].get<double>(), 1e-6)
      << "no vertical parallax along the scan";
}

// A sequence from files (`xray drr --sequence`, then `xray prepare` with markers and angles):
// shown as rocking motion and as stereo pairs N frames apart; its markers are triangulated
// back to the point they were projected from.
TEST(XrayViewCli, PreparedSequenceWithTriangulatedMarkers) {
  const fs::path dir = tempDir("depthcue_xview_seq");
  auto drr = runCommand(kExe + " xray drr phantom:head:32 --geometry " + kGeometry +
                        " --sequence 0:20:10 --out " + (dir / "in" / "f.png").string());
  ASSERT_EQ(drr.status, 0) << drr.err;
  const nlohmann::json point = {5.0, -10.0, 790.0};
  nlohmann::json per = nlohmann::json::array();
  for (double theta : {0.0, 10.0, 20.0}) {
    const auto px = projectPx(point, theta);
    per.push_back({px[0], px[1]});
  }
  std::ofstream(dir / "m.json") << nlohmann::json{{"markers", {{"p", per}}}}.dump();
  auto prep = runCommand(kExe + " xray prepare " + (dir / "in").string() + " --out " +
                         (dir / "out").string() + " --markers " + (dir / "m.json").string() +
                         " --angles 0:10");
  ASSERT_EQ(prep.status, 0) << prep.err;
  const std::string index = (dir / "out" / "sequence.json").string();
  const std::string view =
      kExe + " view " + index + " --system xray --headless --geometry " + kGeometry + " ";
  // On the motion cue a marker names one image, at one of the sequence's angles; after C (the
  // next cue, from the same loaded sequence) it names a pair one frame (10°) apart.
  std::ofstream(dir / "c.txt") << "0 key enter\n1 key c\n2 key enter\n";
  auto motion =
      runCommand(view + "--cue motion --quit-after 3 --input " + (dir / "c.txt").string());
  ASSERT_EQ(motion.status, 0) << motion.err;
  const auto marks = jsonLines(motion.out);
  ASSERT_EQ(marks.size(), 2u) << motion.out;
  ASSERT_TRUE(marks[0].contains("left")) << marks[0].dump();
  EXPECT_FALSE(marks[0].contains("right")) << marks[0].dump();
  const double shown = marks[0]["left"]["theta_deg"].get<double>();
  EXPECT_NEAR(shown, 10.0 * std::round(shown / 10.0), 1e-9) << shown;
  EXPECT_TRUE(shown >= 0.0 && shown <= 20.0) << shown;
  ASSERT_TRUE(marks[1].contains("left") && marks[1].contains("right")) << marks[1].dump();
  EXPECT_NEAR(
      marks[1]["right"]["theta_deg"].get<double>() - marks[1]["left"]["theta_deg"].get<double>(),
      10.0, 1e-9);
  // Pairs 2 frames apart: the first and the last frame.
  auto pairs = runCommand(view + "--cue stereo_motion --frames-apart 2 --mode side-by-side" +
                          confirmAtStart(dir));
  ASSERT_EQ(pairs.status, 0) << pairs.err;
  const auto pair = onlyMarker(pairs);
  ASSERT_TRUE(pair.contains("left") && pair.contains("right")) << pair.dump();
  EXPECT_NEAR(pair["left"]["theta_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(pair["right"]["theta_deg"].get<double>(), 20.0, 1e-9);
  // The index `xray drr` prints carries its geometry: no --geometry needed.
  std::ofstream(dir / "in" / "index.json") << drr.out;
  auto own = runCommand(kExe + " view " + (dir / "in" / "index.json").string() +
                        " --system xray --headless --frames-apart 1" + confirmAtStart(dir));
  ASSERT_EQ(own.status, 0) << own.err;
  const auto first = onlyMarker(own);
  ASSERT_TRUE(first.contains("left") && first.contains("right")) << first.dump();
  EXPECT_NEAR(first["left"]["theta_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(first["right"]["theta_deg"].get<double>(), 10.0, 1e-9);

  // The scenes behind those runs: one frame per image on the motion cue, one per pair of
  // neighbours on stereo-motion, and the sequence's marker triangulated back to its point.
  study::XrayViewRequest req;
  req.source = index;
  req.geometry = kGeometry;
  req.scene.cue = Cue::kMotion;
  auto m = viewFor(req);
  ASSERT_TRUE(m) << m.error().str();
  EXPECT_EQ(m->scene->frameCount(), 3);
  ASSERT_EQ(m->markers.size(), 1u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->markers[0][i], point[i].get<double>(), 5e-3) << i;
  req.scene.cue = Cue::kStereoMotion;
  auto sm = viewFor(req);
  ASSERT_TRUE(sm) << sm.error().str();
  ASSERT_EQ(sm->scene->frameCount(), 2);
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(sm->scene->frame(f).thetaLeftDeg, 10.0 * f, 1e-9) << f;
    EXPECT_NEAR(sm->scene->frame(f).thetaRightDeg, 10.0 * f + 10.0, 1e-9) << f;
  }
  req.framesApart = 2;
  auto apart = viewFor(req);
  ASSERT_TRUE(apart) << apart.error().str();
  ASSERT_EQ(apart->scene->frameCount(), 1);
  EXPECT_NEAR(apart->scene->frame(0).thetaLeftDeg, 0.0, 1e-9);
  EXPECT_NEAR(apart->scene->frame(0).thetaRightDeg, 20.0, 1e-9);
}

// --stereo-angle auto: the right image's angle planned so the pair's largest parallax meets
// the display's budget; the bigger the budget, the wider the pair; the pair shown is the plan.
TEST(XrayViewCli, StereoAnglePlannedForTheBudget) {
  const fs::path dir = tempDir("depthcue_xview_plan");
  double angles[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const double budgetDeg = i == 0 ? 0.5 : 1.0;
    auto r = runCommand(kXview + "--stereo-angle auto --budget " + std::to_string(budgetDeg) +
                        confirmAtStart(dir));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto shown = onlyMarker(r);
    ASSERT_TRUE(shown.contains("left") && shown.contains("right")) << shown.dump();
    EXPECT_NEAR(shown["left"]["theta_deg"].get<double>(), 0.0, 1e-9);
    angles[i] = shown["right"]["theta_deg"].get<double>();

    // The same request in process: the budget on the default (desktop) display, as `view` makes it.
    viewer::StereoOptions so;
    so.budgetDeg = budgetDeg;
    auto display = viewer::sceneParamsFromOptions(so);
    ASSERT_TRUE(display) << display.error().str();
    study::XrayViewRequest req;
    req.source = "phantom:head:64";
    req.geometry = kGeometry;
    req.planBudget = xray::ParallaxBudget::onScreen(budgetDeg, display->display.viewingDistanceMm,
                                                    display->display.mmPerPixelX());
    auto v = viewFor(req);
    ASSERT_TRUE(v) << v.error().str();
    ASSERT_TRUE(v->plan.has_value());
    EXPECT_TRUE(v->plan->met) << v->plan->message;
    EXPECT_NEAR(v->plan->targetPx, req.planBudget->imagePx(), 1e-9);
    EXPECT_NEAR(v->plan->maxParallaxPx, v->plan->targetPx, 0.1);
    EXPECT_NEAR(v->scene->frame(0).thetaRightDeg, v->plan->secondThetaDeg, 1e-12);
    EXPECT_NEAR(angles[i], v->plan->secondThetaDeg, 1e-4) << "the window shows another pair";
  }
  EXPECT_GT(angles[0], 0.0);
  EXPECT_GT(angles[1], angles[0]);
}

// Refusals: one line naming the problem, exit status 2.
TEST(XrayViewCli, RefusalsAreOneClearLine) {
  const fs::path dir = tempDir("depthcue_xview_bad");
  std::ofstream(dir / "in.txt") << "0 move 1 2\n1 jump\n";
  std::ofstream(dir / "seq.json") << R"({"frames": [{"file": "none.png", "theta_deg": 0}]})";
  std::ofstream(dir / "nogeo.json") << R"({"frames": [{"file": "a.png"}]})";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"--mode quad-buffer", "quad-buffer output needs a stereo window"},
           {"--input " + (dir / "in.txt").string(), "in.txt:2: unknown event 'jump'"},
           {"--input " + (dir / "none.txt").string(), "none.txt: file does not exist"},
           {"--stereo-angle 0", "share one gantry angle"},
           {"--window 0.9,0.2", "low < high"},
           {"--stereo-angle wide", "must be degrees or auto"},
       }) {
    auto r = runCommand(kXview + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
  }
  auto seqAuto =
      runCommand(kExe + " view " + (dir / "seq.json").string() +
                 " --system xray --headless --stereo-angle auto --geometry " + kGeometry);
  EXPECT_EQ(seqAuto.status, 2) << seqAuto.err;
  EXPECT_NE(seqAuto.err.find("a sequence's angles"), std::string::npos) << seqAuto.err;
  auto noGeo =
      runCommand(kExe + " view " + (dir / "seq.json").string() + " --system xray --headless");
  EXPECT_EQ(noGeo.status, 2) << noGeo.err;
  EXPECT_NE(noGeo.err.find("names no geometry"), std::string::npos) << noGeo.err;
  auto noAngle = runCommand(kExe + " view " + (dir / "nogeo.json").string() +
                            " --system xray --headless --geometry " + kGeometry);
  EXPECT_EQ(noAngle.status, 2) << noAngle.err;
  EXPECT_NE(noAngle.err.find("no \"theta_deg\""), std::string::npos) << noAngle.err;
}

// The X-ray scene in a real GLFW window under Xvfb shows what the headless loop shows, and C
// switches to the motion cue (new radiographs) without closing the window.
TEST(XrayViewCli, WindowMatchesHeadless) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run is not installed";
  const fs::path dir = tempDir("depthcue_xview_window");
  const std::string args = "view phantom:head:64 --system xray --geometry " + kGeometry +
                           " --mode anaglyph-dubois --quit-after 3 --screenshot ";
  auto head = runCommand(kExe + " " + args + (dir / "h.png").string() + " --headless");
  ASSERT_EQ(head.status, 0) << head.err;
  auto win = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' " + kExe + " " + args +
                        (dir / "w.png").string());
  ASSERT_EQ(win.status, 0) << win.err;
  EXPECT_NE(win.err.find("GLFW window"), std::string::npos) << win.err;
  auto a = readImage((dir / "h.png").string());
  auto b = readImage((dir / "w.png").string());
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->width, b->width);
  ASSERT_EQ(a->height, b->height);
  double worst = 0;
  for (int y = 0; y < a->height; ++y)
    for (int x = 0; x < a->width; ++x)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, static_cast<double>(std::abs(a->at(x, y, c) - b->at(x, y, c))));
  EXPECT_LT(worst, 2.0 / 255.0);
  // A marker on the pair, C, a marker on the motion cue: one image, one of the rocking angles.
  std::ofstream(dir / "in.txt") << "0 key enter\n1 key c\n2 key enter\n";
  auto cue = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' " + kExe +
                        " view phantom:head:32 --system xray --frames 5 --quit-after 4 --input " +
                        (dir / "in.txt").string());
  ASSERT_EQ(cue.status, 0) << cue.err;
  const auto marks = jsonLines(cue.out);
  ASSERT_EQ(marks.size(), 2u) << cue.out << cue.err;
  EXPECT_TRUE(marks[0].contains("right")) << marks[0].dump();
  ASSERT_TRUE(marks[1].contains("left")) << marks[1].dump();
  EXPECT_FALSE(marks[1].contains("right")) << marks[1].dump();
  // Quad-buffer needs a stereo framebuffer, which Mesa does not offer: one line, the other modes.
  auto quad = runCommand("xvfb-run -a -s '-screen 0 1280x1024x24' " + kExe +
                         " view phantom:head:32 --system xray --mode quad-buffer --quit-after 1");
  EXPECT_EQ(quad.status, 2) << quad.err;
  EXPECT_NE(quad.err.find("quad-buffer stereo (GL_STEREO) is not offered"), std::string::npos)
      << quad.err;
  EXPECT_NE(quad.err.find("side-by-side"), std::string::npos) << quad.err;
}

// bench xray-view prints error beside time for every row, and the numbers behind the error:
// the radiograph against a finer step, the radiographs each scene synthesised, patched frames
// against a full redraw (exactly equal), the cursor against its projection.
TEST(XrayViewCli, BenchPrintsErrorBesideTime) {
  auto r = runCommand(kExe +
                      " bench xray-view --source phantom:head:32 --width-px 64 --frames 4 "
                      "--present-frames 20 --reps 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["bench"], "xray-view");
  ASSERT_EQ(j["rows"].size(), 5u);
  for (const auto& row : j["rows"]) {
    EXPECT_GT(row["median_ms"].get<double>(), 0.0) << row.dump();
    EXPECT_FALSE(row["error"].get<std::string>().empty()) << row.dump();
  }
  const auto& drr = j["rows"][0]["checks"];
  ASSERT_TRUE(drr.contains("rmse_vs_quarter_step") && drr.contains("max_vs_quarter_step"))
      << j["rows"][0].dump();
  EXPECT_GT(drr["rmse_vs_quarter_step"].get<double>(), 0.0) << drr.dump();
  EXPECT_GE(drr["max_vs_quarter_step"].get<double>(), drr["rmse_vs_quarter_step"].get<double>());
  EXPECT_LT(drr["max_vs_quarter_step"].get<double>(), 0.01) << drr.dump();
  EXPECT_EQ(j["rows"][1]["checks"]["radiographs"].get<double>(), 2.0) << j["rows"][1].dump();
  EXPECT_EQ(j["rows"][2]["checks"]["radiographs"].get<double>(), 8.0) << j["rows"][2].dump();
  const auto& present = j["rows"][4]["checks"];
  ASSERT_TRUE(present.is_object()) << j["rows"][4].dump();
  EXPECT_GE(present["patched_frames_checked"].get<double>(), 1.0) << present.dump();
  EXPECT_EQ(present["patched_max_vs_full_redraw"].get<double>(), 0.0) << present.dump();
  EXPECT_GE(present["cursor_frames_checked"].get<double>(), 1.0) << present.dump();
  // 0.14 px with the default window, which leaves more of the radiograph white: where the grey
  // is clamped at 1 the cursor's red no longer brackets it and the centroid leans a little.
  EXPECT_LT(present["cursor_px_from_projection"].get<double>(), 0.2) << present.dump();
  EXPECT_GT(j["rows"][4]["fps"].get<double>(), 0.0);
}

}  // namespace
}  // namespace dc
