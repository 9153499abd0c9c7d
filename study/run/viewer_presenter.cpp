#include "study/run/viewer_presenter.h"

namespace dc {

Result<std::unique_ptr<StimulusPresenter>> makeViewerPresenter(const Protocol&) {
  return makeError(ErrorCode::kGl,
                   "this build has no interactive study window yet; run headless with "
                   "--headless --script FILE or --simulated --seed N");
}

}  // namespace dc
