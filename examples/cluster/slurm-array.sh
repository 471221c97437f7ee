#!/usr/bin/env bash
# A facetray table as a Slurm job array: N independent shard jobs, then one merge job that starts only when every
# shard succeeded (docs/cluster.md).
#
#   examples/cluster/slurm-array.sh MODEL STEP OUT.exr [N]
#
# Environment: CPUS (cores per shard job, default 16), TIME (per shard job, default 04:00:00), PARTITION (default:
# the cluster's). Each shard writes OUT.parts/part-K.shard and checkpoints beside it, so resubmitting the same
# command after a failure or a time-out skips finished shards and resumes the others where they stopped.
set -euo pipefail
if [ $# -lt 3 ]; then sed -n '2,10p' "$0" >&2; exit 2; fi
model="$(realpath "$1")" step="$2" out="$(realpath -m "$3")" n="${4:-32}"
facetray="${FACETRAY:-facetray}"
parts="${out%.exr}.parts"
mkdir -p "$parts"
partition=()
[ -n "${PARTITION:-}" ] && partition=(--partition "$PARTITION")

# One shard per array task; an existing shard file is finished work, an existing checkpoint is resumed.
shard_job="part=$parts/part-\$SLURM_ARRAY_TASK_ID.shard; [ -f \"\$part\" ] && exit 0; \
exec $facetray build '$model' --step $step --shard \$SLURM_ARRAY_TASK_ID/$n \
--threads \$SLURM_CPUS_PER_TASK --out \"\$part\" --resume --quiet"
array=$(sbatch --parsable --job-name=facetray-shard --array=0-$((n - 1)) --ntasks=1 \
  --cpus-per-task="${CPUS:-16}" --time="${TIME:-04:00:00}" "${partition[@]}" \
  --output="$parts/shard-%a.log" --wrap "$shard_job")
array="${array%%;*}"  # "jobid;cluster" on federated clusters

merge=$(sbatch --parsable --job-name=facetray-merge --dependency="afterok:$array" --ntasks=1 --cpus-per-task=1 \
  --time=00:30:00 "${partition[@]}" --output="$parts/merge.log" \
  --wrap "exec $facetray merge $parts/part-*.shard --out '$out'")
echo "submitted shards $array (0-$((n - 1))) and merge ${merge%%;*}: $out"
