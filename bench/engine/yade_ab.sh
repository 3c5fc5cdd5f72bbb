#!/usr/bin/env bash
# Talus against YADE polyhedra on the peer scene, in wall time, back to back (docs/performance/engine.md).
# Uses the peer scene definition ../shared/peers/yade_polyhedra.py unchanged (PEERS to override), prepares
# the settled N = 1000 bed once (cached in WORK), then alternates ROUNDS times: YADE 60 timed steps on
# 1 thread, then Talus's CubeBed N = 1000 (frictionless and 27 deg friction) on 1 thread.
#   apt-get install -y yade && bash bench/engine/yade_ab.sh [build/bin/bench_engine]
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
bench=${1:-$repo/build/bin/bench_engine}
peers=${PEERS:-$repo/../shared/peers}
work=${WORK:-/tmp/talus_yade_ab}
rounds=${ROUNDS:-2}
command -v yade >/dev/null || { echo "yade_ab: yade is not installed (apt-get install -y yade)" >&2; exit 1; }
[ -x "$bench" ] || { echo "yade_ab: $bench not found (build the release preset first)" >&2; exit 1; }
bench=$(realpath "$bench")  # the rounds run in $work
mkdir -p "$work"
cp "$peers/yade_polyhedra.py" "$work/"
cd "$work"
# Preparation is chunked by the peer script: repeat until it reports PREP_DONE (about 2200 steps).
for i in $(seq 1 60); do
  grep -qs PREP_DONE prep.log && break
  yade -j 2 -n -x yade_polyhedra.py prep 1000 > prep.log 2>&1
  grep -h PREP prep.log | tail -1
done
grep -q PREP_DONE prep.log || { echo "yade_ab: YADE preparation did not finish" >&2; exit 1; }
for r in $(seq 1 "$rounds"); do
  echo "ROUND $r $(date -u +%H:%M:%S) load $(cut -d' ' -f1-3 /proc/loadavg)"
  yade -j 1 -n -x yade_polyhedra.py time 1000 60 3 2>&1 | grep -E "RESULT|COLLIDER|STATE"
  OMP_NUM_THREADS=1 "$bench" --benchmark_filter='CubeBed/10/10/10/(0|27)/0/' 2>&1 | grep CubeBed
done
