#!/usr/bin/env bash
# Installs the Debian 12 packages Talus needs to build, test and draw charts. Idempotent: when every
# package is already installed it changes nothing (and does not need the network).
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config           # toolchain
  libeigen3-dev libcgal-dev libfcl-dev libccd-dev libhdf5-dev
  libsuitesparse-dev                         # CHOLMOD: the direct solver of flow/
  libtoml11-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev # tests and benchmarks
  gnuplot-nox                                # PNG charts
  pybind11-dev python3-pybind11 python3-dev  # the Python module talus (python/)
  python3-numpy python3-pytest python3-h5py python3-matplotlib  # its tests and examples/python/
  paraview python3-paraview xvfb xauth       # ParaView checks of results.xdmf (tests/paraview/, scripts/render.py)
  clang-14 libclang-rt-14-dev libomp-14-dev  # sanitizer build with the libFuzzer targets (asan preset)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root (missing: ${missing[*]})" >&2; exit 1; }
  sudo=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
