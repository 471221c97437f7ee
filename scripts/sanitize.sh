#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (docs/reliability.md): a Debug/-O1
# build of everything in build-asan (-fsanitize=address,undefined -fno-sanitize-recover=all), then CTest. Run by
# .ci/run after the normal suite. The slowest loops shrink under the sanitizers (FACETRAY_SANITIZED), visibly in
# their output; no test is skipped.
#
#   scripts/sanitize.sh [CTEST_ARGS...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACETRAY_ASAN_BUILD:-$root/build-asan}"
FACETRAY_SETUP_PACKAGES_ONLY=1 source "$root/scripts/setup.sh"
# llvm-16's symbolizer: Debian 12's /usr/bin/llvm-symbolizer points at a missing llvm-14, and reports need lines.
if ! dpkg-query -W -f='${Status}' llvm-16 2>/dev/null | grep -q "install ok installed"; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends llvm-16 >/dev/null
fi

py_args=()
[ -x /usr/bin/python3 ] && py_args=(-DPython3_EXECUTABLE=/usr/bin/python3)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
    -DFACETRAY_SANITIZE=ON -DFACETRAY_BUILD_BENCH=OFF "${py_args[@]}" >/dev/null
fi
log="$build/build.log"
if ! cmake --build "$build" -j"$(nproc)" >"$log" 2>&1; then
  grep -E "error|Error" "$log" | head -40 >&2 || true
  echo "sanitize: build failed; full log in $log" >&2
  exit 1
fi

# Reports with line numbers; leaks inside Open MPI's and the Python interpreter's own start-up are theirs, not ours
# (suppressed by library name in scripts/lsan.supp).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
# Open MPI unloads its plugins at exit, which would leave their leaks as "<unknown module>": keep them loaded.
export OMPI_MCA_mca_base_component_disable_dlclose=1
[ -x /usr/lib/llvm-16/bin/llvm-symbolizer ] && export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-16/bin/llvm-symbolizer
cd "$build"
ctest --output-on-failure -j"$(nproc)" "$@"
