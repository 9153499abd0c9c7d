#!/bin/bash
# Plays a participant at the study window, through the X server as a person's mouse and keys
# would arrive (xdotool's XTEST events). Run inside xvfb-run:
#   window_session.sh TRIALS FEEDBACK_FILE -- COMMAND...
# For trial k it waits for the window titled "... trial k of TRIALS", waits a second, moves the
# pointer to (30 + 7k, 40 + 5k) in the window, presses Up k times and Return. COMMAND's stdin is
# FEEDBACK_FILE (the end-of-session comments); its exit status is this script's.
set -u
trials=$1
feedback=$2
shift 3
"$@" <"$feedback" &
pid=$!
for ((k = 1; k <= trials; k++)); do
  w=$(timeout 120 xdotool search --sync --name "trial $k of $trials( |$)" | head -n 1)
  if [ -z "$w" ]; then
    echo "window_session: no window for trial $k" >&2
    kill "$pid" 2>/dev/null
    wait "$pid"
    exit 3
  fi
  sleep 1
  xdotool mousemove --window "$w" $((30 + 7 * k)) $((40 + 5 * k))
  sleep 0.2
  for ((i = 0; i < k; i++)); do xdotool key Up; done
  sleep 0.2
  xdotool key Return
done
wait "$pid"
