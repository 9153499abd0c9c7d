#include "study/run/volume_scene_loader.h"

#include "study/run/volume_source.h"

namespace dc::study::cli {
using namespace dc::volume;
using namespace dc::viewer;

Result<LoadedScene> loadVolumeScene(const std::string& source, const std::string& tfName,
                                    const StereoOptions& so, const SourceGeometry& geometry,
                                    const std::string& view, CompositeMode compositing,
                                    const std::string& second, const std::string& secondTf) {
  auto params = sceneParamsFromOptions(so);
  if (!params) return std::unexpected(params.error());
  params->render.mode = compositing;
  auto anatomical = resolveView(view, source);
  if (!anatomical) return std::unexpected(anatomical.error());
  auto vol = openSource(source, geometry);
  if (!vol) return std::unexpected(vol.error());
  params->viewFromWorld = viewRotation(*vol, *anatomical);
  if (auto ok = requireFiniteVoxel(*vol, source); !ok) return std::unexpected(ok.error());
  const std::string name =
      !tfName.empty() ? tfName : (source.rfind("phantom:", 0) == 0 ? "phantom-beads" : "auto");
  auto tf = resolveTransferFunction(name, *vol, compositing);
  if (!tf) return std::unexpected(tf.error());
  LoadedScene l;
  l.volume = std::make_unique<Volume>(std::move(*vol));
  const Technique t = params->technique.technique;
  if (t == Technique::kDual ||
      (t == Technique::kVisibility && !params->technique.visibility.geometric)) {
    auto s = openSecondVolume(second, *l.volume);
    if (!s) return std::unexpected(s.error());
    l.second = std::make_unique<Volume>(std::move(*s));
    params->second = {l.second.get(), second, source, std::nullopt};
    if (secondTf != "auto") {
      auto stf = resolveTransferFunction(secondTf, *l.second);
      if (!stf) return std::unexpected(stf.error());
      params->second.tf = std::move(*stf);
    }
  }
  auto scene = VolumeScene::create(*l.volume, *tf, *params);
  if (!scene) return std::unexpected(scene.error());
  l.scene = std::move(*scene);
  l.tf = std::move(*tf);
  return l;
}

}  // namespace dc::study::cli
