// `--renderer auto|raycast|stack`: auto takes the texture stack on hardware GL only, a forced
// stack runs on software GL and says so, and what the stack cannot draw is refused or falls back.
#include "viewer/renderer_choice.h"

#include <gtest/gtest.h>

namespace dc::viewer {
using namespace dc::volume;
namespace {

const GlRendererInfo kHardware{"NVIDIA H100 PCIe/PCIe/SSE2", "NVIDIA Corporation", false};
const GlRendererInfo kLlvmpipe{"llvmpipe (LLVM 15.0.6, 256 bits)", "Mesa", true};

TEST(RendererChoice, SoftwareRasterisersAreKnownByName) {
  // Mesa's CPU rasterisers count as software GL whatever their case; a GPU's name does not.
  EXPECT_TRUE(isSoftwareGl("llvmpipe (LLVM 15.0.6, 256 bits)", "Mesa"));
  EXPECT_TRUE(isSoftwareGl("Gallium 0.4 on SoftPipe", "VMware, Inc."));
  EXPECT_TRUE(isSoftwareGl("Mesa X11 swrast", ""));
  EXPECT_FALSE(isSoftwareGl("NVIDIA H100 PCIe/PCIe/SSE2", "NVIDIA Corporation"));
  EXPECT_FALSE(isSoftwareGl("AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.6)", "AMD"));
}

TEST(RendererChoice, AutoTakesTheStackOnHardwareAndTheRayCasterOnSoftware) {
  // auto: the stack live on a GPU; the ray caster on llvmpipe and on any OSMesa context.
  auto hw = chooseRenderer(VolumeRenderer::kAuto, {kHardware, false, Technique::kPlain});
  ASSERT_TRUE(hw);
  EXPECT_EQ(hw->renderer, VolumeRenderer::kStack);
  EXPECT_NE(hw->why.find("hardware GL (NVIDIA H100"), std::string::npos) << hw->why;
  auto sw = chooseRenderer(VolumeRenderer::kAuto, {kLlvmpipe, false, Technique::kPlain});
  ASSERT_TRUE(sw);
  EXPECT_EQ(sw->renderer, VolumeRenderer::kRaycast);
  EXPECT_NE(sw->why.find("software GL (llvmpipe"), std::string::npos) << sw->why;
  auto osmesa = chooseRenderer(VolumeRenderer::kAuto, {kHardware, true, Technique::kPlain});
  ASSERT_TRUE(osmesa);
  EXPECT_EQ(osmesa->renderer, VolumeRenderer::kRaycast);
  EXPECT_NE(osmesa->why.find("OSMesa"), std::string::npos) << osmesa->why;
}

TEST(RendererChoice, ForcedStackOnSoftwareRunsAndSaysItIsSlow) {
  // A forced stack on software GL is honoured, with the warning in its log line.
  auto c = chooseRenderer(VolumeRenderer::kStack, {kLlvmpipe, false, Technique::kPlain});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->renderer, VolumeRenderer::kStack);
  EXPECT_NE(c->why.find("slow"), std::string::npos) << c->why;
  auto r = chooseRenderer(VolumeRenderer::kRaycast, {kHardware, false, Technique::kPlain});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->renderer, VolumeRenderer::kRaycast);
}

TEST(RendererChoice, StackRefusesTechniquesAndNoContextWhileAutoFallsBack) {
  // The stack draws no focus+context technique and needs a context: forced, a bad-usage error
  // naming the option; auto, the ray caster with the reason.
  for (Technique t :
       {Technique::kRegion, Technique::kProbe, Technique::kDual, Technique::kVisibility}) {
    auto forced = chooseRenderer(VolumeRenderer::kStack, {kHardware, false, t}, "--renderer");
    ASSERT_FALSE(forced);
    EXPECT_EQ(forced.error().code, ErrorCode::kBadUsage);
    EXPECT_NE(
        forced.error().message.find("--renderer stack cannot draw the " + std::string(toString(t))),
        std::string::npos)
        << forced.error().message;
    auto fallback = chooseRenderer(VolumeRenderer::kAuto, {kHardware, false, t});
    ASSERT_TRUE(fallback);
    EXPECT_EQ(fallback->renderer, VolumeRenderer::kRaycast);
    EXPECT_NE(fallback->why.find(std::string(toString(t))), std::string::npos);
  }
  auto none = chooseRenderer(VolumeRenderer::kStack, {std::nullopt, false, Technique::kPlain});
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("needs a window"), std::string::npos);
  auto autoNone = chooseRenderer(VolumeRenderer::kAuto, {std::nullopt, false, Technique::kPlain});
  ASSERT_TRUE(autoNone);
  EXPECT_EQ(autoNone->renderer, VolumeRenderer::kRaycast);
}

TEST(RendererChoice, NamesRoundTrip) {
  // The option's three words parse to the renderers they name, and nothing else parses.
  for (const auto& [r, name] : kVolumeRendererNames) {
    EXPECT_EQ(parseVolumeRenderer(name), r);
    EXPECT_EQ(toString(r), name);
  }
  EXPECT_FALSE(parseVolumeRenderer("gpu"));
}

}  // namespace
}  // namespace dc::viewer
