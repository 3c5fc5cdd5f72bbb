#!/usr/bin/env bash
# Quick start 2/2 (and CI, through .ci/run): installs the packages, builds the release preset into
# build/ and runs every test; builds the asan preset (AddressSanitizer + UBSan, no benchmarks) and runs
# every test again; runs each libFuzzer target for 10,000 inputs (seed 1, reproducible) from its committed
# seeds; installs Talus to a temporary prefix and builds and runs examples/ against it, and imports the
# installed Python package.
#   TALUS_SKIP_ASAN=1  skip the sanitizer build and the fuzzers (local use; CI runs everything)
#   TALUS_FUZZ_STRICT=1  new fuzzing findings fail the run (default: reported, inputs kept)
#   TALUS_FUZZ_RUNS=N, TALUS_FUZZ_SEED=S, TALUS_FUZZ_SECONDS=T  fuzz inputs per target (10000), libFuzzer
#                      seed (1) and time cap per target (90 s; about 25 s are needed on an idle 2-core VM)
#   TALUS_JOBS=N       parallel build and test jobs (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${TALUS_JOBS:-2}
start=$SECONDS
step() { printf '\n== %s (%d s)\n' "$1" $((SECONDS - start)); }

step "packages"
bash scripts/install-deps.sh

step "release build"
cmake --preset release
cmake --build --preset release -j "$jobs"
step "release tests"
ctest --preset release -j "$jobs" --output-on-failure

if [ "${TALUS_SKIP_ASAN:-0}" = 1 ]; then
  step "asan: skipped (TALUS_SKIP_ASAN=1)"
else
  step "asan build"
  cmake --preset asan
  cmake --build --preset asan -j "$jobs"
  step "asan tests"
  ctest --preset asan -j "$jobs" --output-on-failure
  step "fuzzing (libFuzzer, ${TALUS_FUZZ_RUNS:-10000} inputs per target)"
  # Reproducible: a fixed seed and a fixed number of inputs from the committed seeds; the time cap only
  # guards against a machine much slower than this one.
  # New findings are reported, not fatal (TALUS_FUZZ_STRICT=1 makes them fatal): the inputs a fixed seed
  # reaches change with any code change, so they are exploration; fixed findings are replayed by
  # test_reliability above, and those fail the run.
  FUZZ_BIN=build-asan/fuzz/bin FUZZ_SECONDS=${TALUS_FUZZ_SECONDS:-90} FUZZ_SEED=${TALUS_FUZZ_SEED:-1} \
    FUZZ_RUNS=${TALUS_FUZZ_RUNS:-10000} FUZZ_FRESH=1 FUZZ_REPORT_ONLY=$([ "${TALUS_FUZZ_STRICT:-0}" = 1 ] && echo 0 || echo 1) \
    bash scripts/fuzz.sh
fi

step "install + examples/"
prefix=$(mktemp -d "${TMPDIR:-/tmp}/talus-install.XXXXXX")
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix/usr"
cmake -S examples -B "$prefix/build-example" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/usr"
cmake --build "$prefix/build-example" -j "$jobs"
"$prefix/build-example/box_mass_properties"
# The installed Python package imports and runs a case (when the build made it: TALUS_PYTHON).
module=$(find "$prefix/usr" -name '_talus*.so' -print -quit)
if [ -n "$module" ]; then
  PYTHONPATH="$(dirname "$(dirname "$module")")" /usr/bin/python3 -c \
    "import talus; r = talus.run('cases/keyblock/slope_screen.toml', out='$prefix/py', threads=1, progress=False); print('installed talus', talus.__version__, r.summary['status'])"
fi

step "all tests passed"
