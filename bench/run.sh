#!/usr/bin/env bash
# Builds and runs every facetray benchmark, prints their tables and writes bench/results/<date>-<host>.json
# (plus an accuracy-per-cost PNG when matplotlib is available). See docs/performance.md.
#
#   bench/run.sh [BUILD_DIR] [--full] [--only rays,tables,lookup,memory,accuracy,cluster,reflections,simulate] [--threads N] [--jobs N]
#
# BUILD_DIR defaults to build-bench in the repository; it is configured (Release, FACETRAY_BUILD_BENCH=ON) if
# needed. Without --full the benchmarks take about 10 minutes on a 2-core machine (plus their build); --full builds real 1 deg
# tables and uses more directions and rounds (hours on 2 cores).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="$root/build-bench"
full=""
only="rays,tables,lookup,memory,accuracy,cluster,reflections,simulate"
threads=""
jobs=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --full) full="--full" ;;
    --only) only="$2"; shift ;;
    --threads) threads="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    *) build="$(realpath -m "$1")" ;;
  esac
  shift
done

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFACETRAY_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target facetray_bench -j"$jobs"

work="$build/bench-work"
mkdir -p "$work" "$here/results"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

common=(--work "$work")
[[ -n "$full" ]] && common+=("$full")
[[ -n "$threads" ]] && common+=(--threads "$threads")

declare -A seconds
IFS=',' read -ra selected <<<"$only"
for b in "${selected[@]}"; do
  exe="$build/bench/bench_$b"
  if [[ ! -x "$exe" ]]; then echo "run.sh: bench_$b was not built ($exe), skipped" >&2; continue; fi
  echo
  echo "=== bench_$b ==="
  start=$(date +%s.%N)
  "$exe" "${common[@]}" --json "$tmp/$b.json"
  seconds[$b]=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
done

stamp="$(date -u +%Y-%m-%d)-$(hostname -s)"
out="$here/results/$stamp.json"
timing="$(for b in "${!seconds[@]}"; do printf '%s=%s\n' "$b" "${seconds[$b]}"; done)"
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$root" status --porcelain 2>/dev/null | grep -c . || true)"
cpu="$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)"
cores="$(nproc)"
python3 - "$tmp" "$out" "$full" "$commit" "$dirty" "$cpu" "$cores" "$timing" <<'EOF'
import json, os, sys
tmp, out, full, commit, dirty, cpu, cores, timing = sys.argv[1:9]
merged = {"machine": {"cpu_model": cpu, "cores": int(cores)}, "mode": "full" if full else "default",
          "git_commit": commit, "uncommitted_changes": int(dirty),
          "wall_seconds": {k: float(v) for k, v in (l.split("=") for l in timing.split() if l)}}
for name in sorted(os.listdir(tmp)):
    if name.endswith(".json"):
        with open(os.path.join(tmp, name)) as f:
            merged[name[:-5]] = json.load(f)
with open(out + ".tmp", "w") as f:
    json.dump(merged, f, indent=1)
    f.write("\n")
os.replace(out + ".tmp", out)
EOF
echo
echo "results: $out"

if [[ -f "$tmp/accuracy.json" ]]; then
  if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
    /usr/bin/python3 "$here/plot_accuracy.py" "$out" "${out%.json}-accuracy.png"
  else
    echo "accuracy plot skipped: /usr/bin/python3 has no matplotlib (apt-get install python3-matplotlib)"
  fi
fi
