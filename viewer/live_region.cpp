#include "viewer/live_region.h"

#include <algorithm>
#include <cmath>

#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

double msBetween(LiveClock::time_point a, LiveClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// While the point moves, frames redrawn ahead of the one on screen (at the update's lead).
constexpr int kMovingLookahead = 2;

// A running mean that follows the recent cost (the machine's load changes).
double follow(double mean, double sample) {
  return mean > 0 ? 0.7 * mean + 0.3 * sample : sample;
}

}  // namespace

LiveRegion::LiveRegion(FollowedRegion& region, std::vector<Camera> slotCameras, int eyesPerFrame,
                       double framesPerS, const LiveOptions& o, LayerSource layers)
    : region_(region),
      cameras_(std::move(slotCameras)),
      eyes_(std::max(1, eyesPerFrame)),
      frames_(std::max(1, static_cast<int>(cameras_.size()) / std::max(1, eyesPerFrame))),
      framesPerS_(framesPerS),
      o_(o),
      layers_(std::move(layers)),
      slots_(cameras_.size()) {
  worker_ = std::thread([this] { run(); });
}

LiveRegion::~LiveRegion() {
  {
    const std::lock_guard lock(m_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void LiveRegion::request(const FocusPose& pose, int shownFrame) {
  {
    const std::lock_guard lock(m_);
    shownFrame_ = ((shownFrame % frames_) + frames_) % frames_;
    shownAt_ = LiveClock::now();
    if (newestId_ == 0 || !(pose == newest_)) {
      if (newestId_ > startedId_) ++stats_.dropped;  // superseded before its update began
      newest_ = pose;
      ++newestId_;
      ++stats_.posesAsked;
      changedAt_ = LiveClock::now();
    }
  }
  wake_.notify_one();
}

std::shared_ptr<const LiveUpdate> LiveRegion::latest(int slot) const {
  const std::lock_guard lock(m_);
  if (slot < 0 || slot >= static_cast<int>(slots_.size())) return nullptr;
  return slots_[slot];
}

void LiveRegion::noteShown(const LiveUpdate& u) {
  const std::lock_guard lock(m_);
  if (u.pose <= shownId_) return;
  shownId_ = u.pose;
  ++stats_.presented;
  stats_.latencyMs.push_back(msBetween(u.asked, LiveClock::now()));
}

Result<bool> LiveRegion::waitExact(double timeoutS) {
  std::unique_lock lock(m_);
  const auto until = LiveClock::now() + std::chrono::duration_cast<LiveClock::duration>(
                                            std::chrono::duration<double>(timeoutS));
  const auto exact = [&] {
    if (error_) return true;
    for (int f = 0; f < frames_; ++f)
      if (needs(f, newestId_, true)) return false;
    return true;
  };
  const bool ok = done_.wait_until(lock, until, exact);
  if (error_) return std::unexpected(*error_);
  return ok;
}

Result<bool> LiveRegion::waitShown(int frame, double timeoutS) {
  std::unique_lock lock(m_);
  const int f = ((frame % frames_) + frames_) % frames_;
  const auto until = LiveClock::now() + std::chrono::duration_cast<LiveClock::duration>(
                                            std::chrono::duration<double>(timeoutS));
  const bool ok =
      done_.wait_until(lock, until, [&] { return error_ || !needs(f, newestId_, false); });
  if (error_) return std::unexpected(*error_);
  return ok;
}

LiveStats LiveRegion::stats() const {
  const std::lock_guard lock(m_);
  return stats_;
}

std::optional<Error> LiveRegion::failure() const {
  const std::lock_guard lock(m_);
  return error_;
}

std::string LiveRegion::describe() const {
  if (!o_.coarseWhileMoving)
    return "[view] live updates on a worker thread: exact footprints, newest point only";
  return strf(
      "[view] live updates on a worker thread: while the point moves the footprint is drawn "
      "coarsely (every 2nd, 4th or 8th ray, interpolated, within %.0f ms per frame) and refined "
      "to full resolution once it rests for %.0f ms",
      o_.frameBudgetMs, o_.restMs);
}

bool LiveRegion::needs(int frame, std::uint64_t pose, bool exact) const {
  for (int e = 0; e < eyes_; ++e) {
    const auto& u = slots_[static_cast<std::size_t>(frame) * eyes_ + e];
    if (!u || u->pose != pose || (exact && u->stride != 1)) return true;
  }
  return false;
}

std::optional<LiveRegion::Job> LiveRegion::pick(LiveClock::time_point now) const {
  if (newestId_ == 0 || error_) return std::nullopt;
  const bool resting = !o_.coarseWhileMoving || msBetween(changedAt_, now) >= o_.restMs;
  // The frame most likely on screen when this update is done: the display's last frame
  // advanced by the time since it said so and by the update's own time, to the nearest frame
  // (an update much shorter than a frame lands on the frame shown now); then the ones after it.
  int lead = 0;
  if (framesPerS_ > 0 && frames_ > 1)
    lead = static_cast<int>(
        std::lround((msBetween(shownAt_, now) + frameMs_) * framesPerS_ / 1000.0) % frames_);
  // Moving: only the frames about to be shown (the rest may never be shown at this point);
  // resting: every frame, so that the whole motion sequence becomes exact.
  const int ahead = resting ? frames_ : std::min(frames_, kMovingLookahead);
  for (int i = 0; i < ahead; ++i) {
    const int f = (shownFrame_ + lead + i) % frames_;
    if (needs(f, newestId_, resting)) return Job{f, newestId_, newest_, resting, changedAt_};
  }
  return std::nullopt;
}

int LiveRegion::strideFor(const Job& job) const {
  double rays = 0;
  for (int e = 0; e < eyes_; ++e) {
    const Camera& c = cameras_[static_cast<std::size_t>(job.frame) * eyes_ + e];
    rays += static_cast<double>(region_.footprint(c, job.where.centreWorld).area());
  }
  if (exactMsPerRay_ > 0 && rays * exactMsPerRay_ <= o_.frameBudgetMs) return 1;
  if (coarseMsPerRay_ <= 0) return 2;
  for (int s : {2, 4, 8})
    if (rays / (s * s) * coarseMsPerRay_ <= o_.frameBudgetMs) return s;
  return 8;
}

Result<void> LiveRegion::redraw(const Job& job, int& stride,
                                std::vector<std::shared_ptr<const LiveUpdate>>& out) {
  if (!applied_ || !(*applied_ == job.where.shape)) {
    region_.reshape(job.where.shape);
    applied_ = job.where.shape;
  }
  stride = job.resting ? 1 : strideFor(job);
  const auto started = LiveClock::now();
  double rays = 0;
  for (int e = 0; e < eyes_; ++e) {
    const int slot = job.frame * eyes_ + e;
    const Camera& cam = cameras_[slot];
    if (scratch_.width != cam.width || scratch_.height != cam.height)
      scratch_ = Image(cam.width, cam.height, 4);
    auto r = stride == 1 ? region_.update(slot, cam, job.where.centreWorld, scratch_)
                         : region_.updateCoarse(slot, cam, job.where.centreWorld, stride, scratch_);
    if (!r) return std::unexpected(r.error());
    auto u = std::make_shared<LiveUpdate>();
    u->pose = job.pose;
    u->stride = stride;
    u->rect = *r;
    u->asked = job.asked;
    u->where = job.where;
    if (layers_) {
      // The layers depend on the pose only, not the stride: a refinement keeps them.
      const auto before = latest(slot);
      if (before && before->pose == job.pose) {
        u->layers = before->layers;
      } else {
        auto made = layers_(slot, cam, job.where);
        if (!made) return std::unexpected(made.error());
        u->layers = std::move(*made);
      }
    }
    u->pixels = Image(r->width(), r->height(), 4);
    const std::size_t n = static_cast<std::size_t>(r->width()) * 4;
    for (int y = r->y0; y < r->y1; ++y)
      std::copy_n(&scratch_.pixels[(static_cast<std::size_t>(y) * cam.width + r->x0) * 4], n,
                  &u->pixels.pixels[static_cast<std::size_t>(y - r->y0) * n]);
    rays += static_cast<double>(r->area()) / (stride * stride);
    out.push_back(std::move(u));
  }
  const double ms = msBetween(started, LiveClock::now());
  if (rays > 0) {
    double& perRay = stride == 1 ? exactMsPerRay_ : coarseMsPerRay_;
    perRay = follow(perRay, ms / rays);
  }
  frameMs_ = follow(frameMs_, ms);
  return {};
}

void LiveRegion::run() {
  std::unique_lock lock(m_);
  while (!stop_) {
    const auto now = LiveClock::now();
    const std::optional<Job> job = pick(now);
    if (!job) {
      done_.notify_all();
      // A moving point's coarse updates are all made: refine once it has rested.
      const auto rest = changedAt_ + std::chrono::duration_cast<LiveClock::duration>(
                                         std::chrono::duration<double, std::milli>(o_.restMs));
      if (newestId_ > 0 && !error_ && o_.coarseWhileMoving && now < rest)
        wake_.wait_until(lock, rest);
      else
        wake_.wait(lock);
      continue;
    }
    startedId_ = std::max(startedId_, job->pose);
    lock.unlock();
    std::vector<std::shared_ptr<const LiveUpdate>> made;
    int stride = 1;
    const auto started = LiveClock::now();
    auto ok = redraw(*job, stride, made);
    const double ms = msBetween(started, LiveClock::now());
    lock.lock();
    if (!ok) {
      error_ = ok.error();
      continue;
    }
    for (int e = 0; e < eyes_; ++e)
      slots_[static_cast<std::size_t>(job->frame) * eyes_ + e] = made[e];
    if (stride == 1) {
      ++stats_.exactUpdates;
      stats_.exactMs.push_back(ms);
    } else {
      ++stats_.coarseUpdates;
      stats_.coarseMs.push_back(ms);
      stats_.strides.push_back(stride);
    }
    done_.notify_all();
  }
}

}  // namespace dc::viewer
