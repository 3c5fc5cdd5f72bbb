#!/usr/bin/env bash
# check_run.sh RC REGEX OUT -- COMMAND...: runs COMMAND (an mpiexec line), passes when it exits with RC and
# its output matches REGEX (grep -E); OUT is removed first.
set -uo pipefail
rc_want=$1 regex=$2 out=$3
shift 4
rm -rf "$out"
log=$("$@" 2>&1)
rc=$?
printf '%s\n' "$log"
[ "$rc" -eq "$rc_want" ] || { echo "check_run: exit code $rc, expected $rc_want" >&2; exit 1; }
grep -Eq -- "$regex" <<<"$log" || { echo "check_run: output does not match: $regex" >&2; exit 1; }
