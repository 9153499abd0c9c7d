// The keys that place the region or probe act as documented (viewer/focus_keys.h).
#include "viewer/focus_keys.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "viewer/view_loop.h"

namespace dc::viewer {
namespace {

TEST(FocusKeys, FTogglesFollowingAndDetachesAtTheCursor) {
  // F detaches the focus where the cursor is (clamped into the box) and F again re-attaches.
  FocusPlacement p;
  EXPECT_FALSE(applyFocusKey(Key::kJ, {}, true, {0.2, 0.3, 0.4}, p));  // following: no moves
  EXPECT_TRUE(applyFocusKey(Key::kF, {}, true, {0.2, 0.3, 1.4}, p));
  EXPECT_FALSE(p.followsCursor);
  EXPECT_EQ(p.centre, glm::dvec3(0.2, 0.3, 1.0));
  EXPECT_TRUE(applyFocusKey(Key::kF, {}, true, {0.9, 0.9, 0.9}, p));
  EXPECT_TRUE(p.followsCursor);
}

TEST(FocusKeys, MoveTurnAndScaleThePlacedProbe) {
  // J/L, K/I, U/O move by 2 % of the box along x, y, z; X/Y/Z turn by 15° (Shift back);
  // - and = and the wheel scale by 10 %; a region has no shape to turn or scale.
  FocusPlacement p;
  p.followsCursor = false;
  const glm::dvec3 c0 = p.centre;
  EXPECT_TRUE(applyFocusKey(Key::kL, {}, true, {}, p));
  EXPECT_TRUE(applyFocusKey(Key::kI, {}, true, {}, p));
  EXPECT_TRUE(applyFocusKey(Key::kI, {}, true, {}, p));
  EXPECT_TRUE(applyFocusKey(Key::kU, {}, true, {}, p));
  EXPECT_NEAR(p.centre.x - c0.x, kFocusStep, 1e-12);
  EXPECT_NEAR(p.centre.y - c0.y, 2 * kFocusStep, 1e-12);
  EXPECT_NEAR(p.centre.z - c0.z, -kFocusStep, 1e-12);
  EXPECT_TRUE(applyFocusKey(Key::kJ, {}, true, {}, p));
  EXPECT_TRUE(applyFocusKey(Key::kK, {}, true, {}, p));
  EXPECT_TRUE(applyFocusKey(Key::kO, {}, true, {}, p));
  EXPECT_NEAR(glm::length(p.centre - (c0 + glm::dvec3(0, kFocusStep, 0))), 0.0, 1e-12);

  EXPECT_TRUE(applyFocusKey(Key::kY, {}, true, {}, p));
  EXPECT_TRUE(applyFocusKey(Key::kZ, {true}, true, {}, p));
  EXPECT_EQ(p.shape.rotationDeg, glm::dvec3(0, kFocusTurnDeg, -kFocusTurnDeg));
  for (int i = 0; i < 12; ++i) EXPECT_TRUE(applyFocusKey(Key::kY, {}, true, {}, p));
  EXPECT_NEAR(p.shape.rotationDeg.y, 13 * kFocusTurnDeg - 360.0, 1e-9);  // kept in (−180, 180]

  const glm::dvec3 s0 = p.shape.size;
  EXPECT_TRUE(applyFocusKey(Key::kEqual, {}, true, {}, p));
  EXPECT_NEAR(p.shape.size.x, s0.x * kFocusGrow, 1e-12);
  EXPECT_TRUE(applyFocusKey(Key::kMinus, {}, true, {}, p));
  EXPECT_NEAR(p.shape.size.x, s0.x, 1e-12);
  EXPECT_TRUE(applyFocusScroll(-2.0, true, p));
  EXPECT_NEAR(p.shape.size.y, s0.y / (kFocusGrow * kFocusGrow), 1e-12);

  FocusPlacement r;
  r.followsCursor = false;
  EXPECT_FALSE(applyFocusKey(Key::kX, {}, false, {}, r));
  EXPECT_FALSE(applyFocusKey(Key::kEqual, {}, false, {}, r));
  EXPECT_FALSE(applyFocusScroll(1.0, false, r));
  EXPECT_EQ(r.shape, FocusShape{});
  EXPECT_TRUE(applyFocusKey(Key::kO, {}, false, {}, r));  // the region moves
}

TEST(FocusKeys, StayInsideTheBoxAndTheProbesRange) {
  // Repeated moves stop at the box's faces; sizes stay within [0.01, 2] of the edge.
  FocusPlacement p;
  p.followsCursor = false;
  for (int i = 0; i < 100; ++i) {
    (void)applyFocusKey(Key::kL, {}, true, {}, p);
    (void)applyFocusKey(Key::kMinus, {}, true, {}, p);
  }
  EXPECT_EQ(p.centre.x, 1.0);
  EXPECT_EQ(p.shape.size.x, kFocusSizeMin);
  EXPECT_TRUE(applyFocusScroll(1e9, true, p));
  EXPECT_LE(p.shape.size.x, kFocusSizeMax);
  EXPECT_FALSE(applyFocusScroll(std::nan(""), true, p));
}

TEST(FocusKeys, ScriptsNameTheKeysWithShift) {
  // A view script names the focus keys, shift+x turning back.
  const auto path = std::filesystem::temp_directory_path() / "depthcue_focus_keys.txt";
  std::ofstream(path) << "0 key f\n1 key shift+x\n1 key x\n2 key minus\n2 key equal\n3 key o\n";
  auto events = loadScriptedInput(path.string());
  ASSERT_TRUE(events) << events.error().str();
  ASSERT_EQ(events->size(), 6u);
  EXPECT_EQ((*events)[0].key, Key::kF);
  EXPECT_EQ((*events)[1].key, Key::kX);
  EXPECT_TRUE((*events)[1].shift);
  EXPECT_FALSE((*events)[2].shift);
  EXPECT_EQ((*events)[3].key, Key::kMinus);
  EXPECT_EQ((*events)[4].key, Key::kEqual);
  EXPECT_EQ((*events)[5].key, Key::kO);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dc::viewer
