// The volume scene's frames through the presenter: a frame uploaded once with the cursor's
// patches drawn over it shows what the fully composed frame shows.
#include <vector>

#include <gtest/gtest.h>

#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/render_context.h"
#include "viewer/volume_scene.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// A cached frame with the cursor's patches on top equals the fully composed frame.
TEST(GlPresenter, CachedFrameWithPatchesEqualsFullImage) {
  auto ph = makeBeadsPhantom({48, 48, 48}, glm::dvec3(1), {{{24, 24, 24}, 6, 1000}});
  ASSERT_TRUE(ph);
  TransferFunction tf({{0, {1, 1, 1}}, {1000, {1, 1, 1}}}, {{0, 0.0}, {300, 0.0}, {1000, 0.4}});
  VolumeSceneParams p;
  p.display = *builtinDisplayProfile("desktop");
  p.mode = OutputMode::kSideBySideFull;
  p.eyeWidthPx = p.eyeHeightPx = 64;
  auto scene = VolumeScene::create(ph->volume, tf, p);
  ASSERT_TRUE(scene);
  auto frames = (*scene)->precompute();
  ASSERT_TRUE(frames);
  Cursor3D cursor({20, 26, 30});
  Image full;
  ASSERT_TRUE((*scene)->present((*frames)[0], &cursor, full));
  std::vector<ImagePatch> patches;
  ASSERT_TRUE((*scene)->presentPatches((*frames)[0], cursor, patches));
  ASSERT_EQ(patches.size(), 2u);  // one window per eye half
  auto ctx = makeOffscreenContext(full.width, full.height);
  ASSERT_TRUE(ctx);
  auto presenter = GlPresenter::create();
  ASSERT_TRUE(presenter);
  ASSERT_TRUE(presenter->cacheFrames({&(*frames)[0].composed}));
  ASSERT_TRUE(presenter->drawCached(0, patches, full.width, full.height));
  const Image cached = (*ctx)->readPixels();
  ASSERT_TRUE(presenter->draw(full, full.width, full.height));
  const Image direct = (*ctx)->readPixels();
  EXPECT_EQ(cached.pixels, direct.pixels);
  EXPECT_FALSE(presenter->drawCached(1, patches, full.width, full.height));
}

}  // namespace
}  // namespace dc::viewer
