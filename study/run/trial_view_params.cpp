#include "study/run/trial_view_params.h"

#include "study/run/dataset_features.h"
#include "volume/base/format.h"

namespace dc::study {
using namespace dc::viewer;

viewer::TrialViewParams trialViewParams(const TrialStimulus& st) {
  const auto& d = st.protocol.display;
  const auto& v = st.system.volume;
  TrialViewParams p;
  p.source = st.dataset.source;
  p.system = std::string(toString(st.system.system));
  p.xrayStereoAngleDeg = st.system.xray.stereoAngleDeg;
  p.xrayStereoAngleAuto = st.system.xray.stereoAngleAuto;
  p.xrayMotionRangeDeg = st.system.xray.motionRangeDeg;
  p.xrayMotionFrames = st.system.xray.motionFrames;
  p.xrayWindow = st.system.xray.window;
  p.cue = std::string(toString(st.trial.cue));
  p.screenWidthMm = d.screenWidthMm;
  p.screenHeightMm = d.screenHeightMm;
  p.viewingDistanceMm = d.viewingDistanceMm;
  p.widthPx = d.resolutionPx[0];
  p.heightPx = d.resolutionPx[1];
  p.budgetDeg = d.parallaxBudgetDeg;
  p.stereoOutput = d.stereoOutput;
  p.stereoCamera = v.stereoCamera;
  p.compositing = v.compositing;
  p.transferFunction = v.transferFunction;
  p.imageSize = v.imageSize;
  p.amplitudeDeg = v.motionAmplitudeDeg;
  p.periodS = v.motionPeriodS;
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
  p.targetCue = std::string(toString(cue));
  p.highlightUnit.reset();
  p.highlightRadiusUnit = 0;
  if (cue == TargetCue::kHighlight && f && f->radiusUnit > 0) {
    p.highlightUnit = stimulus.trial.targetUnit;
    p.highlightRadiusUnit = f->radiusUnit;
  }
}

}  // namespace dc::study
