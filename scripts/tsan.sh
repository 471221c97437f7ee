#!/usr/bin/env bash
# ThreadSanitizer on the table builder's threaded paths (docs/reliability.md, "Thread safety"): the builder and
# cluster tests (TBB workers filling one value array while the calling thread checkpoints and reports; the MPI
# driver's solver threads, tile pool and outbox) built with -fsanitize=thread in build-tsan.
#
#   scripts/tsan.sh [GTEST_FILTER]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FACETRAY_TSAN_BUILD:-$root/build-tsan}"
FACETRAY_SETUP_PACKAGES_ONLY=1 source "$root/scripts/setup.sh"
filter="${1:-TableBuilder.*:BoxTable.*:ShardBuild.*:Merge.*:Checkpoint.*}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DFACETRAY_SANITIZE_THREAD=ON \
    -DFACETRAY_BUILD_BENCH=OFF -DFACETRAY_BUILD_PYTHON=OFF -DFACETRAY_WITH_MPI=OFF >/dev/null
fi
cmake --build "$build" --target test_builder -j"$(nproc)" >"$build/build.log" 2>&1 ||
  { tail -30 "$build/build.log" >&2; exit 1; }
# TBB and Embree are not instrumented: their own synchronisation is invisible to TSan (scripts/tsan.supp).
export TSAN_OPTIONS="suppressions=$root/scripts/tsan.supp:halt_on_error=1:second_deadlock_stack=1"
"$build/tests/test_builder" --gtest_filter="$filter"
