#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang-16 with ASan + UBSan) and runs each for a while, from its seed
# corpus and dictionary, then prints executions, exec/s, corpus size and findings per target (docs/reliability.md).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 60 s, every target)
#
# Findings (crash-*, leak-*, timeout-*, oom-* files) land in build-fuzz/findings/TARGET/; the exit status is 1 if
# any target found one. The corpus grows in build-fuzz/corpus/TARGET (the seeds in tests/fuzz/corpus are read only).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(obj mesh model spad csv exr environment directions checkpoint shard control)
build="${FACETRAY_FUZZ_BUILD:-$root/build-fuzz}"

packages=(clang-16 libclang-rt-16-dev llvm-16)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
FACETRAY_SETUP_PACKAGES_ONLY=1 source "$root/scripts/setup.sh"  # the project's own packages

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang-16 -DCMAKE_CXX_COMPILER=clang++-16 \
  -DFACETRAY_FUZZ=ON -DFACETRAY_BUILD_TESTS=OFF -DFACETRAY_BUILD_BENCH=OFF -DFACETRAY_BUILD_PYTHON=OFF \
  -DFACETRAY_WITH_MPI=OFF >/dev/null
cmake --build "$build" --target facetray_fuzz -j"$(nproc)" >"$build/fuzz-build.log" 2>&1 ||
  { tail -30 "$build/fuzz-build.log" >&2; exit 1; }

# Line numbers in reports: Debian 12's /usr/bin/llvm-symbolizer points at a missing llvm-14.
export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-16/bin/llvm-symbolizer
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
# Leaks inside third-party libraries that are triaged in docs/reliability.md (assimp#5946) are not findings.
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"

printf '%-12s %12s %10s %8s %9s\n' target executions exec/s corpus findings
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  dict=()
  [ -f "$root/tests/fuzz/dict/$t.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  log="$build/findings/$t.log"
  # Inputs a little larger than the seeds: the text formats slow down with length, and large inputs find little more.
  case "$t" in spad|csv|model|directions|environment) max_len=8192 ;; *) max_len=65536 ;; esac
  # -rss_limit_mb and -timeout turn a huge allocation or a hang into a finding; -fork 0 keeps one process.
  "$build/fuzz/fuzz_$t" "$corpus" "$root/tests/fuzz/corpus/$t" "${dict[@]}" -max_total_time="$seconds" \
    -rss_limit_mb=2048 -timeout=10 -max_len="$max_len" -print_final_stats=1 -artifact_prefix="$findings/" \
    >"$log" 2>&1 || true
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  files=$(find "$corpus" -type f | wc -l)
  found=$(find "$findings" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'slow-unit-*' \) | wc -l)
  printf '%-12s %12s %10s %8s %9s\n' "$t" "${runs:-?}" "${rate:-?}" "$files" "$found"
  [ "$found" -eq 0 ] || status=1
done
echo "logs and findings: $build/findings/"
exit $status
