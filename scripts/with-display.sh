#!/usr/bin/env bash
# Runs a command with a private virtual X display (Xvfb), for ParaView's pvbatch on a machine without a
# screen:  scripts/with-display.sh pvbatch scripts/render.py out/default/results.xdmf
# Xvfb picks a free display itself (-displayfd), so runs started together never race for one (as the
# numbers `xvfb-run -a` guesses can). -noreset: by default an X server resets when its last client
# disconnects, and ParaView connects twice (a capability probe, then the render window): on a loaded
# machine the second connection arrived during the reset and was hung up ("bad X server connection",
# SIGABRT). The server ends with the command, whose exit code is returned.
set -uo pipefail
fd_file=$(mktemp)
Xvfb -displayfd 3 -screen 0 1600x1200x24 -nolisten tcp -noreset 3>"$fd_file" 2>"$fd_file.log" &
xvfb=$!
trap 'kill "$xvfb" 2>/dev/null; wait "$xvfb" 2>/dev/null; rm -f "$fd_file" "$fd_file.log"' EXIT
for _ in $(seq 1 300); do
  [ -s "$fd_file" ] && break
  kill -0 "$xvfb" 2>/dev/null || { echo "with-display.sh: Xvfb did not start:" >&2; cat "$fd_file.log" >&2; exit 1; }
  sleep 0.1
done
display=$(head -n1 "$fd_file")
[ -n "$display" ] || { echo "with-display.sh: Xvfb gave no display in 30 s" >&2; exit 1; }
DISPLAY=":$display" "$@"
