// Ending a session early and cleanly: SIGINT (Ctrl+C) and SIGTERM, or Esc confirmed in the
// window, ask the session to stop; the trial runner stops before the next frame, keeps every
// committed trial and marks the session aborted (resumable). One process-wide flag, because a
// signal handler can reach nothing else.
#pragma once

namespace dc::study {

// Installs the SIGINT and SIGTERM handlers (once; the flag is cleared).
void installStopSignals();
[[nodiscard]] bool stopRequested();
void requestStop();
// The signal that asked to stop, or 0 (Esc, or nothing).
[[nodiscard]] int stopSignal();

}  // namespace dc::study
