#include "volume/base/progress.h"

#include <unistd.h>

#include <atomic>
#include <cmath>

#include "volume/base/format.h"

namespace dc {

Progress::Progress(std::string task, int total, bool enabled)
    : Progress(std::move(task), total, enabled, stderr, isatty(STDERR_FILENO) == 1) {}

Progress::Progress(std::string task, int total, bool enabled, std::FILE* out, bool terminal)
    : task_(std::move(task)),
      total_(total),
      enabled_(enabled),
      terminal_(terminal),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  finish();
}

std::string Progress::duration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  if (seconds < 10) return strf("%.1f s", seconds);
  if (seconds < 60) return strf("%.0f s", seconds);
  const auto s = static_cast<long long>(std::lround(seconds));
  if (s < 3600) return strf("%lld min %02lld s", s / 60, s % 60);
  return strf("%lld h %02lld min", s / 3600, (s % 3600) / 60);
}

namespace {
std::atomic<bool> gLoadProgress{true};
}  // namespace

void setLoadProgress(bool enabled) {
  gLoadProgress = enabled;
}

bool loadProgress() {
  return gLoadProgress;
}

void Progress::step(std::string_view what) {
  ++done_;
  if (!enabled_ || !out_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < showAfterS_) return;
  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "literal" + std::string.
  std::string line = strf("%s: %d", task_.c_str(), done_);
  if (total_ > 0) line += strf("/%d", total_);
  if (!what.empty()) line.append(" ").append(what);
  line.append(" (").append(duration(elapsed));
  // The rest at the mean pace so far: steps of one task are alike enough for a rough guide.
  if (total_ > 0 && done_ < total_)
    line.append(", about ").append(duration(elapsed / done_ * (total_ - done_))).append(" left");
  line += ')';
  if (terminal_) {
    std::fprintf(out_, "\r%s\033[K", line.c_str());
    open_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (open_ && out_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  open_ = false;
}

}  // namespace dc
