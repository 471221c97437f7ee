#!/usr/bin/env bash
# The cost of a change, in one run on one machine: builds bench_rays at BASE (a commit) and at the working tree,
# runs both on the same models, alternating BASE / HEAD for ROUNDS rounds so the machine's noise hits both alike,
# and prints the solver's time per direction at equal settings (R/128, depth 2, the solver's default) and the
# ratio HEAD / BASE. Writes bench/results/<date>-<host>-compare-<base>.json.
#
#   bench/compare_commits.sh BASE [--models aquarius,lro,sample-10k] [--rounds 3]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
base="${1:?usage: compare_commits.sh BASE [--models LIST] [--rounds N]}"
shift
models="aquarius,lro,sample-10k"
rounds=3
while [[ $# -gt 0 ]]; do
  case "$1" in
    --models) models="$2"; shift ;;
    --rounds) rounds="$2"; shift ;;
    *) echo "compare_commits.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

sha="$(git -C "$root" rev-parse --short "$base")"
tree="$root/build-compare/$sha-src"
if [[ ! -d "$tree" ]]; then
  mkdir -p "$root/build-compare"
  git -C "$root" worktree add --detach "$tree" "$sha" >/dev/null
fi
configure() {  # SRC BUILD
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DFACETRAY_BUILD_BENCH=ON -DFACETRAY_BUILD_TESTS=OFF \
    -DFACETRAY_BUILD_PYTHON=OFF >/dev/null
  cmake --build "$2" --target bench_rays -j"$(nproc)" >/dev/null
}
configure "$tree" "$root/build-compare/$sha"
configure "$root" "$root/build-bench"

work="$root/build-compare/work"
mkdir -p "$work" "$here/results"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for r in $(seq 1 "$rounds"); do
  for side in base head; do
    exe="$root/build-bench/bench/bench_rays"
    [[ $side == base ]] && exe="$root/build-compare/$sha/bench/bench_rays"
    echo "round $r: $side" >&2
    "$exe" --models "$models" --work "$work/$side" --json "$tmp/$side-$r.json" >/dev/null
  done
done

out="$here/results/$(date -u +%Y-%m-%d)-$(hostname -s)-compare-$sha.json"
python3 - "$tmp" "$rounds" "$sha" "$(git -C "$root" rev-parse --short HEAD)" "$out" <<'EOF'
import json, os, sys
tmp, rounds, base, head, out = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
runs = {s: [json.load(open(os.path.join(tmp, f"{s}-{r}.json"))) for r in range(1, rounds + 1)] for s in ("base", "head")}
rows = []
print(f"time for 12 directions, best of {rounds} alternating runs x 3 rounds each (R/128; uniform = depth 0, adaptive = depth 2)")
print(f"{'model':12} {'layout':7} {'variant':16} {'base s':>9} {'head s':>9} {'head/base':>10}")
for model in runs["head"][0]["models"]:
    for li, layout in enumerate(("table", "solve")):
        for variant in ("solver uniform", "solver adaptive", "raw all-hits"):
            best = {s: min(r["models"][model]["layouts"][li]["variants"][variant]["best_s"] for r in runs[s])
                    for s in runs}
            ratio = best["head"] / best["base"]
            rows.append({"model": model, "layout": layout, "variant": variant, "base_s": best["base"],
                         "head_s": best["head"], "head_over_base": ratio})
            print(f"{model:12} {layout:7} {variant:16} {best['base']:9.4f} {best['head']:9.4f} {ratio:10.3f}")
json.dump({"base": base, "head": head, "machine": runs["head"][0]["machine"], "rows": rows}, open(out + ".tmp", "w"), indent=1)
os.replace(out + ".tmp", out)
print(f"results: {out}")
EOF
