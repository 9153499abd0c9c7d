#include "study/run/session_stop.h"

#include <csignal>

namespace dc::study {
namespace {

volatile std::sig_atomic_t gStop = 0;  // 0, -1 (asked in the window) or the signal's number

extern "C" void onStopSignal(int sig) {
  gStop = sig;
}

}  // namespace

void installStopSignals() {
  gStop = 0;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stopRequested() {
  return gStop != 0;
}
void requestStop() {
  if (gStop == 0) gStop = -1;
}
int stopSignal() {
  return gStop > 0 ? static_cast<int>(gStop) : 0;
}

}  // namespace dc::study
