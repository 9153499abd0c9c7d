// Progress of long work (benches, stimulus preparation, DRR sequences, exports) on stderr: one
// line per step with the elapsed time and an estimate of the time left, rewritten in place
// (\r) when stderr is a terminal and one line per step otherwise (logs, pipes, tests). Never
// on stdout, which carries the commands' results; silent when disabled (--quiet).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace dc {

class Progress {
 public:
  // `task` names the work ("bench raycast"); `total` steps are expected (0: unknown, no
  // estimate). Writes to stderr, in place when it is a terminal.
  Progress(std::string task, int total, bool enabled = true);
  // For tests: any stream, terminal or not.
  Progress(std::string task, int total, bool enabled, std::FILE* out, bool terminal);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // One more step done: "bench raycast: 3/12 CThead 8 threads (4.2 s, about 12.6 s left)".
  void step(std::string_view what);
  // Ends an in-place line (called by the destructor too).
  void finish();
  // Prints nothing until `seconds` have passed since the start: work that ends sooner stays
  // silent (a volume read that takes 0.2 s), longer work shows every step from then on.
  void showAfter(double seconds) { showAfterS_ = seconds; }
  [[nodiscard]] int done() const { return done_; }

  // "0.8 s", "42 s", "3 min 20 s", "1 h 05 min".
  [[nodiscard]] static std::string duration(double seconds);

 private:
  std::string task_;
  int total_ = 0, done_ = 0;
  bool enabled_ = true, terminal_ = false, open_ = false;
  std::FILE* out_ = nullptr;
  std::chrono::steady_clock::time_point start_;
  double showAfterS_ = 0;
};

// Whether reading a volume shows progress for reads long enough to need it (default on; the
// commands' --quiet turns it off for the process). Read by the format readers.
void setLoadProgress(bool enabled);
[[nodiscard]] bool loadProgress();

}  // namespace dc
