#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang + ASan + UBSan) and runs each for a bounded time on its
# seed corpus. Exits non-zero when any target finds a crash, a sanitizer report or a broken invariant.
#
#   scripts/fuzz.sh                  # 5 targets x 60 s (FUZZ_SECONDS), build in build-fuzz
#   FUZZ_SECONDS=600 scripts/fuzz.sh case_parser cutter
#
#   FUZZ_BIN=build-asan/fuzz/bin FUZZ_SECONDS=30 scripts/fuzz.sh   # CI: targets already built by the asan preset
#
# Environment: FUZZ_SECONDS (per target, default 60), FUZZ_BUILD (build folder, default
# <repo>/build-fuzz), CC/CXX (default clang-14/clang++-14), FUZZ_JOBS (build jobs, default 2),
# FUZZ_BIN (folder of already built fuzz_<target> executables: nothing is built; corpus, artifacts and
# logs then go to FUZZ_BUILD, default <FUZZ_BIN>/..), FUZZ_SEED (libFuzzer -seed; with FUZZ_RUNS the run
# is reproducible: same binary, corpus and seed give the same inputs), FUZZ_RUNS (-runs: executions per
# target; FUZZ_SECONDS still caps the time), FUZZ_FRESH=1 (start from the committed seeds only: the
# work corpus of earlier runs is emptied first, so a CI run does not depend on what an earlier one found),
# FUZZ_REPORT_ONLY=1 (report findings and exit 0; see the end of this script).
# Crash inputs land in $FUZZ_BUILD/artifacts/<target>/; new corpus entries in $FUZZ_BUILD/corpus/<target>/
# (the committed seeds in fuzz/corpus/ are never modified). Logs: $FUZZ_BUILD/logs/<target>.log.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZ_BUILD:-$repo/build-fuzz}
seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-2}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(case_parser polyhedron cutter contact flow)

if [ -n "${FUZZ_BIN:-}" ]; then
  bin=$(cd "$FUZZ_BIN" && pwd)
  build=${FUZZ_BUILD:-$(dirname "$bin")}
else
  bin=$build/bin
  export CC=${CC:-clang-14} CXX=${CXX:-clang++-14}
  # -O1 -g with assertions on (Eigen and Talus asserts are worth keeping while fuzzing); -O1 keeps the
  # CGAL translation units affordable to compile.
  cmake -S "$repo/fuzz" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_C_FLAGS_DEBUG="-O1 -g" \
    -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE >/dev/null
  cmake --build "$build" --target $(printf 'fuzz_%s ' "${targets[@]}") -j "$jobs"
fi

# Leak checking is off: CGAL and toml11 keep static caches that LeakSanitizer reports at exit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=()
mkdir -p "$build/logs"
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t
  artifacts=$build/artifacts/$t
  [ "${FUZZ_FRESH:-0}" = 1 ] && rm -rf "$corpus"
  mkdir -p "$corpus" "$artifacts"
  extra=()
  [ -n "${FUZZ_SEED:-}" ] && extra+=(-seed="$FUZZ_SEED")
  [ -n "${FUZZ_RUNS:-}" ] && extra+=(-runs="$FUZZ_RUNS")
  echo "== fuzz_$t: ${seconds} s${FUZZ_RUNS:+, at most $FUZZ_RUNS runs}${FUZZ_SEED:+, seed $FUZZ_SEED}"
  # -timeout: one input taking longer than 10 s is reported as a hang; -rss_limit_mb bounds memory.
  if "$bin/fuzz_$t" "$corpus" "$repo/fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 "${extra[@]}" \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" >"$build/logs/$t.log" 2>&1; then
    grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)|^#[0-9]+.*DONE' "$build/logs/$t.log" | tail -n 3 || true
  else
    echo "fuzz_$t FAILED (log $build/logs/$t.log, inputs in $artifacts/):"
    grep -E 'ERROR|INVARIANT|runtime error|SUMMARY' "$build/logs/$t.log" | head -n 5 || true
    failed+=("$t")
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzing found failures in: ${failed[*]}"
  # FUZZ_REPORT_ONLY=1 (the test script's default): report, keep the inputs, exit 0. A fixed-seed run
  # is reproducible only for a fixed binary: any code change moves the coverage map and so the
  # inputs libFuzzer tries, and a defect found that way is new exploration, not a regression (those
  # are the committed inputs replayed by test_reliability, which fail the tests).
  [ "${FUZZ_REPORT_ONLY:-0}" = 1 ] && { echo "fuzzing: report only (FUZZ_REPORT_ONLY=1): inputs kept in $build/artifacts/"; exit 0; }
  exit 1
fi
echo "fuzzing: no failures in ${targets[*]} (${seconds} s each)"
