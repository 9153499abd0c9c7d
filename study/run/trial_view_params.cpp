#include "study/run/trial_view_params.h"

#include "study/run/dataset_features.h"
#include "volume/base/format.h"

namespace dc::study {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

OutputMode outputMode(StereoOutput o) {
  switch (o) {
    case StereoOutput::kAnaglyph:
      return OutputMode::kAnaglyphDubois;
    case StereoOutput::kQuadBuffer:
      return OutputMode::kQuadBuffer;
    case StereoOutput::kSideBySide:
      return OutputMode::kSideBySideFull;
    case StereoOutput::kInterlaced:
      break;
  }
  return OutputMode::kRowInterlaced;
}

CameraModel cameraModel(StereoCamera c) {
  switch (c) {
    case StereoCamera::kOffAxis:
      return CameraModel::kOffAxis;
    case StereoCamera::kOnAxis:
      return CameraModel::kOnAxis;
    case StereoCamera::kToeIn:
      break;
  }
  return CameraModel::kToeIn;
}

CompositeMode compositeMode(Compositing c) {
  switch (c) {
    case Compositing::kDvr:
      return CompositeMode::kDvr;
    case Compositing::kMip:
      return CompositeMode::kMip;
    case Compositing::kMinip:
      return CompositeMode::kMinip;
    case Compositing::kWap:  // weighted additive projection
      break;
  }
  return CompositeMode::kAdditive;
}

std::string tissuePresetName(TissuePreset t) {
  switch (t) {
    case TissuePreset::kBone:
      return "ct-bone";
    case TissuePreset::kSoftTissue:
      return "ct-soft-tissue";
    case TissuePreset::kSkin:
      break;
  }
  return "ct-skin";
}

// auto: anterior for a file, the volume's own axes for a phantom (its stimuli keep their look).
std::optional<AnatomicalView> anatomicalView(const DatasetSpec& d) {
  switch (d.view) {
    case DatasetView::kAuto:
      if (d.isPhantom()) return std::nullopt;
      return AnatomicalView::kAnterior;
    case DatasetView::kVolume:
      return std::nullopt;
    case DatasetView::kAnterior:
      return AnatomicalView::kAnterior;
    case DatasetView::kPosterior:
      return AnatomicalView::kPosterior;
    case DatasetView::kLeft:
      return AnatomicalView::kLeft;
    case DatasetView::kRight:
      return AnatomicalView::kRight;
    case DatasetView::kSuperior:
      return AnatomicalView::kSuperior;
    case DatasetView::kInferior:
      break;
  }
  return AnatomicalView::kInferior;
}

}  // namespace

std::string transferFunctionName(const DatasetSpec& dataset,
                                 const TransferFunctionSetting& setting) {
  if (dataset.isPhantom()) return "phantom-beads";
  return setting.tissue ? tissuePresetName(*setting.tissue) : setting.nameOrPath;
}

TrialViewParams trialViewParams(const TrialStimulus& st) {
  const study::DisplayProfile& d = st.protocol.display;
  const VolumeSettings& v = st.system.volume;
  const XraySettings& x = st.system.xray;
  TrialViewParams p;
  p.source = st.dataset.source;
  if (st.system.system == StudySystem::kVolume && st.system.volume.technique.needsSecond())
    p.secondSource = st.dataset.second;
  p.spacingMm = st.dataset.spacingMm;
  p.orientation = st.dataset.orientation;
  p.view = anatomicalView(st.dataset);
  p.system = st.system.system;
  p.cue = st.trial.cue;
  p.mode = outputMode(d.stereoOutput);
  p.display.name = "protocol";
  p.display.screenWidthMm = d.screenWidthMm;
  p.display.screenHeightMm = d.screenHeightMm;
  p.display.widthPx = d.resolutionPx[0];
  p.display.heightPx = d.resolutionPx[1];
  p.display.viewingDistanceMm = d.viewingDistanceMm;
  p.display.defaultMode = p.mode;
  p.budgetDeg = d.parallaxBudgetDeg;
  p.camera = cameraModel(v.stereoCamera);
  p.imageSize = v.imageSize;
  p.motion.amplitudeDeg = v.motionAmplitudeDeg;
  p.motion.periodS = v.motionPeriodS;
  p.render.mode = compositeMode(v.compositing);
  p.renderer = v.renderer == VolumeRendererSetting::kStack     ? viewer::VolumeRenderer::kStack
               : v.renderer == VolumeRendererSetting::kRaycast ? viewer::VolumeRenderer::kRaycast
                                                               : viewer::VolumeRenderer::kAuto;
  if (v.technique.name == VolumeTechnique::kRegion) {
    const TechniqueSetting& t = v.technique;
    p.technique.technique = volume::Technique::kRegion;
    p.technique.roi = {{t.roi[0], t.roi[1], t.roi[2]}, t.r0, t.a0, t.l, t.h};
    p.technique.contextThreshold = t.contextThreshold;
    p.technique.partialStorage = t.partialStorage;
  } else if (v.technique.name == VolumeTechnique::kDual) {
    const TechniqueSetting& t = v.technique;
    p.technique.technique = volume::Technique::kDual;
    p.technique.roi = {{t.roi[0], t.roi[1], t.roi[2]}, t.r0, t.a0, t.l, t.h};
    p.technique.contextThreshold = t.contextThreshold;
    p.technique.focusIsFirst = t.focusIsFirst;
  } else if (v.technique.name == VolumeTechnique::kVisibility) {
    const VisibilitySetting& t = v.technique.visibility;
    volume::VisibilityParams& q = p.technique.visibility;
    p.technique.technique = volume::Technique::kVisibility;
    if (t.window) q.window = {(*t.window)[0], (*t.window)[1], (*t.window)[2]};
    q.geometric = t.roiRadii.has_value();
    if (t.roiRadii) {
      const auto& c = v.technique.roi;
      q.centre = {c[0], c[1], c[2]};
      q.radii = {(*t.roiRadii)[0], (*t.roiRadii)[1], (*t.roiRadii)[2]};
    }
    q.visibility = t.visibility;
    q.iterations = t.iterations;
    q.exponent = t.exponent;
    q.discardBelow = t.discardBelow;
    q.bins = t.bins;
  } else if (v.technique.name == VolumeTechnique::kProbe) {
    const ProbeSetting& t = v.technique.probe;
    p.technique.technique = volume::Technique::kProbe;
    const auto vec = [](const std::array<double, 3>& a) { return glm::dvec3(a[0], a[1], a[2]); };
    p.technique.probe.centre = vec(t.centre);
    p.technique.probe.size = vec(t.size);
    p.technique.probe.rotationDeg = vec(t.rotationDeg);
    p.technique.probe.p = t.p;
    p.technique.probe.q = t.q;
    p.technique.probe.rho = t.rho;
    p.technique.probe.beta = t.beta;
  }
  p.transferFunction = transferFunctionName(st.dataset, v.transferFunction);
  p.xray = {x.stereoAngleDeg, x.stereoAngleAuto, x.motionRangeDeg,
            x.motionFrames,   x.window,          x.attenuation};
  p.title = strf("DepthCue study: %s - trial %d of %d%s", st.protocol.name.c_str(), st.number,
                 st.count, st.trial.isPractice ? " (practice)" : "");
  setTargetCue(st, p);
  return p;
}

void setTargetCue(const TrialStimulus& stimulus, viewer::TrialViewParams& p) {
  const FeaturePoint* f = findFeature(stimulus.dataset, stimulus.trial.feature);
  p.instruction = f && !f->instruction.empty() ? f->instruction
                  : f                          ? f->name
                                               : stimulus.trial.feature;
  const TargetCue cue = stimulus.protocol.trials.targetCue;
  p.highlightUnit.reset();
  p.highlightRadiusUnit = 0;
  p.referenceUnit.reset();
  p.referenceRadiusUnit = 0;
  switch (cue) {
    case TargetCue::kHighlight:
      if (f && f->radiusUnit > 0) {
        p.highlightUnit = stimulus.trial.targetUnit;
        p.highlightRadiusUnit = f->radiusUnit;
      }
      break;
    case TargetCue::kReference:
      p.referenceUnit = stimulus.trial.targetUnit;
      p.referenceRadiusUnit = f ? f->radiusUnit : 0.0;
      break;
    case TargetCue::kText:
      break;
  }
}

}  // namespace dc::study
