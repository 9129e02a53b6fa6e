#!/bin/bash
# A tmdopt bench as a SLURM job array: one shard per array task, then one merge job that
# starts when every task has succeeded.
#
# On the login node:
#     examples/slurm/bench-array.sh CONFIG OUT SHARDS
# checks CONFIG (tmdopt bench --dry-run), submits this script as an array of SHARDS tasks
# (task I runs `tmdopt bench --shard I/SHARDS`), and a merge job depending on the array
# (`tmdopt bench merge --out OUT`). OUT must be on a filesystem every node sees; each
# task writes only OUT/shard-I-of-SHARDS/. Tasks run with --resume, so a task that was
# preempted or requeued keeps the runs it finished. Resubmitting the same command after a
# failure redoes only what is missing.
#
# Edit the #SBATCH lines for your cluster (partition, account, time). TMDOPT names the
# binary (default: tmdopt on PATH). Each task uses its --cpus-per-task as rayon threads.
#SBATCH --job-name=tmdopt-bench
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=tmdopt-bench-%A_%a.out
set -euo pipefail
TMDOPT=${TMDOPT:-tmdopt}

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    # Inside the array: run this task's shard.
    export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
    exec "$TMDOPT" bench --config "$1" --out "$2" --shard "$SLURM_ARRAY_TASK_ID/$3" --resume
fi

if [ $# -ne 3 ]; then
    echo "usage: $0 CONFIG OUT SHARDS" >&2
    exit 2
fi
config=$1 out=$2 shards=$3
case $shards in
    '' | *[!0-9]* | 0) echo "SHARDS: expected a positive integer, got '$shards'" >&2; exit 2 ;;
esac
"$TMDOPT" bench --config "$config" --out "$out" --dry-run --shard "0/$shards"
array=$(sbatch --parsable --array="0-$((shards - 1))" "$0" "$config" "$out" "$shards")
array=${array%%;*} # --parsable prints "jobid" or "jobid;cluster"
merge=$(sbatch --parsable --job-name=tmdopt-merge --cpus-per-task=1 --time=00:30:00 \
    --dependency="afterok:$array" --output="tmdopt-merge-%j.out" \
    --wrap="$(printf '%q ' "$TMDOPT" bench merge --out "$out")")
echo "submitted array job $array ($shards shards) and merge job $merge into $out"
