#!/usr/bin/env bash
# Shared set-up for scripts/run.sh and scripts/test.sh: installs missing Debian 12 packages, configures, builds.
# Idempotent: a second run finds every package present and rebuilds only what changed.
set -euo pipefail

FACETRAY_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FACETRAY_BUILD="${FACETRAY_BUILD:-$FACETRAY_ROOT/build}"
export FACETRAY_ROOT FACETRAY_BUILD

packages=(
  build-essential cmake pkg-config
  libembree-dev libeigen3-dev libtbb-dev libopenexr-dev openexr libboost-dev
  libassimp-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libtinygltf-dev libdraco-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-modeling-data-dev libocct-foundation-dev
  libocct-ocaf-dev libocct-visualization-dev
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib
  libnetcdf-dev python3-xarray python3-netcdf4
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# scripts/sanitize.sh and scripts/fuzz.sh need the packages only; they configure their own build folders.
if [ -n "${FACETRAY_SETUP_PACKAGES_ONLY:-}" ]; then
  return 0 2>/dev/null || exit 0
fi

# Debian's numpy and pybind11 serve /usr/bin/python3, not a pyenv python3 that may come first on PATH.
py_args=()
[ -x /usr/bin/python3 ] && py_args=(-DPython3_EXECUTABLE=/usr/bin/python3)

if [ ! -f "$FACETRAY_BUILD/CMakeCache.txt" ]; then
  # Benchmarks stay out of the test path; bench/run.sh configures them on.
  cmake -S "$FACETRAY_ROOT" -B "$FACETRAY_BUILD" -DCMAKE_BUILD_TYPE=Release -DFACETRAY_BUILD_BENCH=OFF "${py_args[@]}" >/dev/null
fi
log="$FACETRAY_BUILD/build.log"
if ! cmake --build "$FACETRAY_BUILD" -j"$(nproc)" >"$log" 2>&1; then
  grep -E "error|Error" "$log" | head -40 >&2 || true
  echo "setup: build failed; full log in $log" >&2
  exit 1
fi
