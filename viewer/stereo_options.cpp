#include "viewer/stereo_options.h"

#include <algorithm>

#include "volume/base/format.h"
#include "volume/data_units.h"
#include "volume/tf_fit.h"

namespace dc::viewer {
using namespace dc::volume;

std::string cameraModelList() {
  return nameList(kCameraModelNames);
}

Result<TransferFunction> resolveTransferFunction(const std::string& nameOrPath) {
  const auto names = TransferFunction::presetNames();
  if (std::find(names.begin(), names.end(), nameOrPath) != names.end()) {
    return TransferFunction::preset(nameOrPath);
  }
  return TransferFunction::load(nameOrPath);
}

Result<TransferFunction> resolveTransferFunction(const std::string& nameOrPath,
                                                 const Volume& volume, CompositeMode mode) {
  const auto names = TransferFunction::presetNames();
  if (nameOrPath == "auto") return autoTransferFunction(detectDataUnits(volume), mode);
  if (std::find(names.begin(), names.end(), nameOrPath) != names.end())
    return fittedPreset(nameOrPath, detectDataUnits(volume));
  return TransferFunction::load(nameOrPath);
}

Result<VolumeSceneParams> sceneParamsFromOptions(const StereoOptions& o) {
  VolumeSceneParams p;
  auto display = resolveDisplayProfile(o.display);
  if (!display) return std::unexpected(display.error());
  p.display = *display;
  p.mode = p.display.defaultMode;
  if (!o.mode.empty()) {
    auto m = parseOutputMode(o.mode);
    if (!m)
      return badUsage("unknown output mode \"" + o.mode + "\" (one of " + outputModeList() + ")");
    p.mode = *m;
  }
  auto cue = parseCue(o.cue);
  if (!cue) return badUsage("unknown cue \"" + o.cue + "\" (" + nameList(kCueNames) + ")");
  p.cue = *cue;
  auto cam = parseCameraModel(o.camera);
  if (!cam) return badUsage("unknown camera \"" + o.camera + "\" (" + cameraModelList() + ")");
  p.model = *cam;
  auto strategy = parsePairStrategy(o.strategy);
  if (!strategy) {
    return badUsage("unknown pair strategy \"" + o.strategy + "\" (" +
                    nameList(kPairStrategyNames) + ")");
  }
  p.strategy = *strategy;
  auto motion = parseMotionKind(o.motion);
  if (!motion) {
    return badUsage("unknown motion \"" + o.motion + "\" (" + nameList(kMotionKindNames) + ")");
  }
  p.motion.kind = *motion;
  p.motion.amplitudeDeg = o.amplitudeDeg;
  p.motion.periodS = o.periodS;
  p.motion.frames = o.frames;
  if (o.eyeSeparationMm >= 0) p.eyeSeparationMm = o.eyeSeparationMm;
  p.budgetDeg = o.budgetDeg;
  if (o.size < 0 || o.size > 8192) return badUsage("--size must lie in [0, 8192] pixels per eye");
  p.eyeWidthPx = p.eyeHeightPx = o.size;
  p.azimuthDeg = o.azimuthDeg;
  p.elevationDeg = o.elevationDeg;
  p.technique = o.technique;
  p.regionFollowsCursor = o.regionFollowsCursor;
  p.regionPartialStorage = o.regionPartialStorage;
  return p;
}

Result<StereoImage> renderStereoImage(const Volume& volume, TransferFunction tf,
                                      const VolumeSceneParams& p) {
  if (p.mode == OutputMode::kQuadBuffer) {
    return badUsage("quad-buffer output needs a stereo window; for an image choose one of " +
                    outputModeList(false));
  }
  auto scene = VolumeScene::create(volume, std::move(tf), p);
  if (!scene) return std::unexpected(scene.error());
  auto rig = (*scene)->rigAt(0);
  if (!rig) return std::unexpected(rig.error());
  auto frame = (*scene)->renderFrame(0);
  if (!frame) return std::unexpected(frame.error());
  StereoImage out;
  if (auto ok = (*scene)->present(*frame, nullptr, out.image); !ok) {
    return std::unexpected(ok.error());
  }
  out.summary = strf("%s %s, eye separation %.2f mm%s; ", std::string(toString(p.mode)).c_str(),
                     std::string(toString(p.model)).c_str(), rig->eyeSeparationMm(),
                     rig->usedFallbackSeparation() ? " (0.028 d fallback)" : "") +
                rig->parallaxReport().summary();
  return out;
}

}  // namespace dc::viewer
