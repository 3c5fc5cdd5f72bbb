#!/usr/bin/env bash
# Runs a command with a private virtual X display (Xvfb), for ParaView's pvbatch on a machine without a
# screen:  scripts/with-display.sh pvbatch scripts/render.py out/default/results.xdmf
# Xvfb picks a free display itself (-displayfd) instead of a guessed number (`xvfb-run -a` guesses, and two
# runs started together can collide). On a loaded machine a new server occasionally refuses pvbatch's
# first connection ("bad X server connection", SIGABRT, exit 134); then the command is run once more on a
# fresh server, at most 3 times, and any other exit code is returned at once.
set -uo pipefail
fd_file=$(mktemp)
xvfb=
cleanup() {
  [ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null
  wait "$xvfb" 2>/dev/null
  xvfb=
}
trap 'cleanup; rm -f "$fd_file"' EXIT
for attempt in 1 2 3; do
  : >"$fd_file"
  Xvfb -displayfd 3 -screen 0 1600x1200x24 -nolisten tcp 3>"$fd_file" 2>/dev/null &
  xvfb=$!
  for _ in $(seq 1 300); do
    [ -s "$fd_file" ] && break
    kill -0 "$xvfb" 2>/dev/null || { echo "with-display.sh: Xvfb did not start" >&2; exit 1; }
    sleep 0.1
  done
  display=$(head -n1 "$fd_file")
  [ -n "$display" ] || { echo "with-display.sh: Xvfb gave no display in 30 s" >&2; exit 1; }
  DISPLAY=":$display" "$@"
  rc=$?
  cleanup
  [ "$rc" -eq 134 ] && [ "$attempt" -lt 3 ] || exit "$rc"
  echo "with-display.sh: the command aborted on display :$display (attempt $attempt); again on a new server" >&2
done
