#!/usr/bin/env bash
# Run a handsim study as a Slurm job array, one shard per array task, then merge the shards in a
# job that starts once every shard has succeeded.
#
#   tools/cluster/study-slurm.sh SHARDS OUT TASK [handsim study flags...]
#
# e.g. tools/cluster/study-slurm.sh 20 results/grip tasks/arms-grip.toml --runs 100 --optimizer sa --seed 1
#
# Each array task I runs
#   handsim study TASK FLAGS --shard I/SHARDS --threads $SLURM_CPUS_PER_TASK --resume --out OUT/shard-I
# (--resume: a requeued or preempted task continues from its checkpoints; on a first start it
# simply starts). The merge job runs
#   handsim study merge OUT/shard-* --out OUT/merged
#
# Environment (all optional):
#   HANDSIM        the handsim binary (default: handsim on PATH)
#   CPUS           CPUs per array task (default 4); passed as --threads
#   TIME           time limit per array task (default 24:00:00)
#   SBATCH_EXTRA   more sbatch options for both jobs, e.g. "--partition=long --account=lab"
#   DRY_RUN=1      print the sbatch commands instead of submitting
set -euo pipefail

if [[ $# -lt 3 ]]; then
    sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
shards=$1 out=$2 task=$3
shift 3
if [[ -z $out ]]; then
    echo "study-slurm.sh: OUT must not be empty" >&2
    exit 2
fi
if ! [[ $shards =~ ^[1-9][0-9]*$ ]]; then
    echo "study-slurm.sh: SHARDS must be a positive integer, got '$shards'" >&2
    exit 2
fi
handsim=${HANDSIM:-handsim}
cpus=${CPUS:-4}
time_limit=${TIME:-24:00:00}
read -r -a extra <<<"${SBATCH_EXTRA:-}"

mkdir -p "$out"
# The study command, quoted once here; \$ defers the array variables to the job's shell.
study=$(printf '%q ' "$handsim" study "$task" "$@")
study+="--shard \$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT --threads \${SLURM_CPUS_PER_TASK:-1}"
study+=" --resume --out $(printf '%q' "$out")/shard-\$SLURM_ARRAY_TASK_ID"
merge="$(printf '%q ' "$handsim") study merge $(printf '%q' "$out")/shard-* --out $(printf '%q' "$out")/merged"

run() {
    if [[ ${DRY_RUN:-0} == 1 ]]; then
        printf '%q ' "$@" >&2
        echo >&2
        echo 12345 # a stand-in job id
    else
        "$@"
    fi
}

array_id=$(run sbatch --parsable "${extra[@]}" \
    --job-name=handsim-study --array="0-$((shards - 1))" \
    --cpus-per-task="$cpus" --time="$time_limit" --requeue \
    --output="$out/slurm-%A_%a.out" \
    --wrap="$study" | tail -n 1)
array_id=${array_id%%;*} # --parsable may append ";cluster"
echo "submitted shards: job array $array_id (0-$((shards - 1)))" >&2

merge_id=$(run sbatch --parsable "${extra[@]}" \
    --job-name=handsim-study-merge --dependency="afterok:$array_id" \
    --cpus-per-task=1 --time=01:00:00 \
    --output="$out/slurm-merge-%j.out" \
    --wrap="$merge" | tail -n 1)
echo "submitted merge: job $merge_id (after every shard succeeds) -> $out/merged" >&2
