// Live updates of a followed region (seed 000's region or seed 001's probe) over precomputed
// frames, as an interactive visualisation system makes them: the display loop never waits for
// the ray caster. One persistent worker thread redraws the footprint for the newest point
// (a point superseded before its update began is dropped, never queued): while it moves only
// the frame about to be shown and the one after it, once it rests every frame; the display pastes
// whatever update each slot has finished last. While the point moves an update may be coarse (every
// 2nd/4th/8th ray, interpolated, as the measured cost allows within a frame budget); once the
// point rests, every slot is refined to the exact update.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "viewer/followed_region.h"

namespace dc::viewer {

struct LiveOptions {
  bool coarseWhileMoving = true;
  double restMs = 150;        // the point rests once unchanged this long
  double frameBudgetMs = 25;  // a moving update of one frame's eyes aims at this
};

// Where the region is: its centre (world) and, for the probe, its shape; and the points whose
// front layers (viewer/cursor.h) each update carries, drawn with it (the markers, then the
// cursor), so that the display casts no ray of its own.
struct FocusPose {
  glm::dvec3 centreWorld{0.0};
  FocusShape shape;
  std::vector<glm::dvec3> sprites;
  bool operator==(const FocusPose&) const = default;
};

using LiveClock = std::chrono::steady_clock;

// A finished update of one slot: its footprint and the pixels over it.
struct LiveUpdate {
  std::uint64_t pose = 0;  // 1, 2, ...: one per change of the point or shape
  int stride = 1;          // 1: exact; s > 1: every s-th ray, interpolated
  volume::PixelRect rect;
  volume::Image pixels;         // rect-sized RGBA
  LiveClock::time_point asked;  // when its pose was first asked for
  FocusPose where;              // the pose it shows
  // The front layer of each of where.sprites with the region at where.centreWorld (in the
  // slot's camera); empty without a layer source.
  std::vector<FrontLayer> layers;
};

// Makes the front layers of pose.sprites for one slot, on the worker thread (so it may use the
// FollowedRegion, which only the worker calls while the LiveRegion lives).
using LayerSource = std::function<Result<std::vector<FrontLayer>>(
    int slot, const volume::Camera& camera, const FocusPose& pose)>;

struct LiveStats {
  std::int64_t posesAsked = 0;                       // distinct points (and shapes) asked for
  std::int64_t dropped = 0;                          // superseded before any update of them began
  std::int64_t coarseUpdates = 0, exactUpdates = 0;  // per frame (all its shown eyes)
  std::int64_t presented = 0;     // display frames that showed a pose newer than the one before
  std::vector<double> latencyMs;  // asked → first shown, per presented pose
  std::vector<double> coarseMs, exactMs;  // worker time per frame update
  std::vector<int> strides;               // of the coarse updates
};

class LiveRegion {
 public:
  // slotCameras: frame f's eyes are slots f·eyesPerFrame .. f·eyesPerFrame + eyesPerFrame − 1
  // (as FollowedRegion's slots, already prepared); framesPerS: how fast the shown frame
  // advances (0: one frame). The region must outlive this; nothing else may call it meanwhile.
  // layers (optional): each update's front layers, made with it.
  LiveRegion(FollowedRegion& region, std::vector<volume::Camera> slotCameras, int eyesPerFrame,
             double framesPerS, const LiveOptions& o, LayerSource layers = {});
  ~LiveRegion();
  LiveRegion(const LiveRegion&) = delete;
  LiveRegion& operator=(const LiveRegion&) = delete;

  // The display's wish, once per presented frame: the region at `pose` while frame `shownFrame`
  // is on screen. Never blocks on the worker.
  void request(const FocusPose& pose, int shownFrame);
  // The update a slot shows now (null before its first), and noting that the display showed it.
  [[nodiscard]] std::shared_ptr<const LiveUpdate> latest(int slot) const;
  void noteShown(const LiveUpdate& u);
  // Blocks until every slot holds the exact update of the newest pose (true), the worker
  // failed (its error), or the timeout passed (false).
  [[nodiscard]] Result<bool> waitExact(double timeoutS);
  // Blocks until frame `frame`'s shown eyes hold an update (coarse or exact) of the newest
  // pose (true), the worker failed (its error), or the timeout passed (false): a trial's first
  // frame waits for it so that the participant's first stimulus shows the region and cursor.
  [[nodiscard]] Result<bool> waitShown(int frame, double timeoutS);
  [[nodiscard]] LiveStats stats() const;
  // The worker's error, once an update failed (it makes no more).
  [[nodiscard]] std::optional<Error> failure() const;
  [[nodiscard]] std::string describe() const;

 private:
  struct Job {
    int frame = -1;
    std::uint64_t pose = 0;
    FocusPose where;
    bool resting = false;
    LiveClock::time_point asked;
  };
  void run();
  // Under the lock: the next frame to redraw, if any.
  [[nodiscard]] std::optional<Job> pick(LiveClock::time_point now) const;
  [[nodiscard]] bool needs(int frame, std::uint64_t pose, bool exact) const;
  [[nodiscard]] int strideFor(const Job& job) const;
  // Outside the lock: the job's eyes, at the stride it chooses.
  [[nodiscard]] Result<void> redraw(const Job& job, int& stride,
                                    std::vector<std::shared_ptr<const LiveUpdate>>& out);

  FollowedRegion& region_;
  const std::vector<volume::Camera> cameras_;
  const int eyes_, frames_;
  const double framesPerS_;
  const LiveOptions o_;
  const LayerSource layers_;

  mutable std::mutex m_;
  std::condition_variable wake_, done_;
  bool stop_ = false;
  std::optional<Error> error_;
  FocusPose newest_;
  std::uint64_t newestId_ = 0, startedId_ = 0;
  LiveClock::time_point changedAt_;
  int shownFrame_ = 0;
  LiveClock::time_point shownAt_;  // when the display last said which frame it shows
  std::vector<std::shared_ptr<const LiveUpdate>> slots_;
  std::uint64_t shownId_ = 0;  // the newest pose the display has shown
  LiveStats stats_;

  // The worker's own: the shape applied to the region, the cost per ray and per frame.
  std::optional<FocusShape> applied_;
  double exactMsPerRay_ = 0, coarseMsPerRay_ = 0, frameMs_ = 0;
  volume::Image scratch_;
  std::thread worker_;  // last: started once everything above is set
};

}  // namespace dc::viewer
