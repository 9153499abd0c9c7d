#!/bin/bash
# Plays a participant at the study window, through the X server as a person's mouse and keys
# would arrive (xdotool's XTEST events). Run inside xvfb-run:
#   window_session.sh TRIALS FEEDBACK_FILE -- COMMAND...
# It follows the window's title: while it says "preparing" it clicks and presses Return (input
# that must never become an answer); on a block or practice screen it waits half a second and
# presses Return; for trial k (title "... trial k of TRIALS") it waits a second, moves the
# pointer to (-40 + 7k, -20 + 5k) from the window's centre, presses Up k times and Return; at
# the comments box it types FEEDBACK_FILE's first line and Return. With ESC_AT=k it instead
# presses Esc in trial k, then another key (the session goes on), then Esc twice (it ends).
# A trial's reference screen (title "... the target; press Enter") gets Return after half a
# second; with REF_AGAIN=k the participant presses R in trial k, looks for half a second, and
# presses Return to go back before answering.
# With FOCUS_KEYS="f l ..." it presses those keys in each trial after the Up keys (placing a
# followed region or probe).
# FIRST=k starts at trial k (a resumed session). With SHOTS=DIR it saves the screen (import) at the first preparing screen and trial 1.
# It reports "window_session: N inputs while preparing" on stderr; COMMAND's exit status is
# its own.
set -u
trials=$1
feedback=$2
shift 3
"$@" </dev/null &
pid=$!
shot() { [ -n "${SHOTS:-}" ] && [ ! -e "$SHOTS/$1.png" ] && import -window root "$SHOTS/$1.png" 2>/dev/null; }
w=$(timeout 120 xdotool search --sync --name "DepthCue study" | head -n 1)
if [ -z "$w" ]; then
  echo "window_session: no study window" >&2
  kill "$pid" 2>/dev/null
  wait "$pid"
  exit 3
fi
k=${FIRST:-1}
noise=0
deadline=$((SECONDS + 180))  # moved on whenever the window asks for something
while kill -0 "$pid" 2>/dev/null && [ $SECONDS -lt $deadline ]; do
  title=$(xdotool getwindowname "$w" 2>/dev/null) || break
  [ "$title" != "${last:-}" ] && deadline=$((SECONDS + 180))
  last=$title
  case "$title" in
  *preparing*)
    shot preparing
    xdotool mousemove --window "$w" 20 20 click 1 key Return
    noise=$((noise + 2))
    sleep 0.1
    ;;
  *"when ready"* | *"target is shown"*)
    sleep 0.5
    shot break
    xdotool key Return
    sleep 0.5
    ;;
  *"the target; press Enter"*)
    sleep 0.5
    shot reference
    xdotool key Return
    sleep 0.3
    ;;
  *comments*)
    sleep 0.5
    xdotool type --delay 20 "$(head -n 1 "$feedback")"
    sleep 0.3
    xdotool key Return
    sleep 1
    ;;
  *"trial $k of $trials"*)
    sleep 1
    shot trial
    eval "$(xdotool getwindowgeometry --shell "$w")"
    xdotool mousemove --window "$w" $((WIDTH / 2 - 40 + 7 * k)) $((HEIGHT / 2 - 20 + 5 * k))
    sleep 0.2
    for ((i = 0; i < k; i++)); do xdotool key Up; done
    sleep 0.2
    for key in ${FOCUS_KEYS:-}; do xdotool key "$key"; done
    [ -n "${FOCUS_KEYS:-}" ] && sleep 0.5
    if [ "${REF_AGAIN:-0}" = "$k" ]; then
      xdotool key r
      sleep 0.5
      shot reference-again
      xdotool key Return
      sleep 0.5
    fi
    if [ "${ESC_AT:-0}" = "$k" ]; then
      xdotool key Escape
      sleep 0.5
      xdotool key a
      sleep 0.5
      xdotool key Escape
      sleep 0.5
      xdotool key Escape
    else
      xdotool key Return
    fi
    k=$((k + 1))
    sleep 0.3
    ;;
  *) sleep 0.1 ;;
  esac
done
echo "window_session: $noise inputs while preparing" >&2
if kill -0 "$pid" 2>/dev/null && [ $SECONDS -ge $deadline ]; then
  echo "window_session: the window stayed at \"$title\" for 180 s" >&2
  kill "$pid"
fi
wait "$pid"
