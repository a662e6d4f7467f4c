#!/usr/bin/env bash
# Run a handsim study as SHARDS shards with GNU parallel (on this machine, or on several with
# PARALLEL_SSH="--sshloginfile nodes.txt" and a shared file system), then merge them.
#
#   tools/cluster/study-parallel.sh SHARDS OUT TASK [handsim study flags...]
#
# e.g. tools/cluster/study-parallel.sh 4 results/grip tasks/arms-grip.toml --runs 100 --optimizer sa --seed 1
#
# Each job I runs
#   handsim study TASK FLAGS --shard I/SHARDS --threads THREADS --resume --out OUT/shard-I
# and, once all succeeded,
#   handsim study merge OUT/shard-0 ... --out OUT/merged
# Running the script again after an interruption resumes every shard (--resume).
#
# Environment (all optional):
#   HANDSIM        the handsim binary (default: handsim on PATH)
#   JOBS           shards run at once (default: SHARDS)
#   THREADS        --threads of each shard (default: cores / JOBS, at least 1)
#   PARALLEL_SSH   extra GNU parallel options, e.g. "--sshloginfile nodes.txt"
set -euo pipefail

if [[ $# -lt 3 ]]; then
    sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
shards=$1 out=$2 task=$3
shift 3
if [[ -z $out ]]; then
    echo "study-parallel.sh: OUT must not be empty" >&2
    exit 2
fi
if ! [[ $shards =~ ^[1-9][0-9]*$ ]]; then
    echo "study-parallel.sh: SHARDS must be a positive integer, got '$shards'" >&2
    exit 2
fi
command -v parallel >/dev/null || {
    echo "study-parallel.sh: GNU parallel is not installed (apt install parallel)" >&2
    exit 2
}
handsim=${HANDSIM:-handsim}
jobs=${JOBS:-$shards}
cores=$(nproc 2>/dev/null || echo 1)
threads=${THREADS:-$(((cores / jobs) > 0 ? cores / jobs : 1))}
read -r -a ssh <<<"${PARALLEL_SSH:-}"

mkdir -p "$out"
# --halt soon,fail=1: after a failure start no new shard, let running ones reach a checkpoint.
seq 0 $((shards - 1)) | parallel --halt soon,fail=1 --jobs "$jobs" "${ssh[@]}" \
    --joblog "$out/parallel.log" \
    "$handsim" study "$task" "$@" --shard "{}/$shards" --threads "$threads" \
    --resume --out "$out/shard-{}"

dirs=()
for ((i = 0; i < shards; i++)); do dirs+=("$out/shard-$i"); done
rm -rf "$out/merged"
"$handsim" study merge "${dirs[@]}" --out "$out/merged"
echo "merged study: $out/merged" >&2
