#!/usr/bin/env bash
# A campaign as a Slurm array job of N shards, then a merge that runs only
# when every shard has succeeded.
#
#   scripts/campaign.sbatch N OUT [campaign options...]
#
# Run from a login node (where `sbatch` works, not under Slurm), it submits
#   1. itself as an array job `--array=0-(N-1)`: each task runs
#      `rayproof campaign --shard auto --out OUT/shard-ID [options]`, the
#      shard taken from SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT;
#   2. itself again, `--dependency=afterok:ARRAY_ID`: `rayproof campaign
#      merge OUT/shard-*/report.json --out OUT/merged`, which refuses a
#      missing, doubled or foreign shard. A shard that fails (an exact
#      cross-check failure exits 1) cancels the merge
#      (--kill-on-invalid-dep=yes) instead of leaving it pending.
# and prints both job ids. With RAYPROOF_SBATCH_WAIT=1 it waits for the
# merge (sbatch --wait) and exits with its status.
#
# OUT must be on a file system every node sees (the shards write there,
# the merge reads there); it must not hold an earlier run's shards.
# RAYPROOF names the binary (default: `rayproof` on PATH, else
# target/release/rayproof of the submit directory). Each task gets
# --cpus-per-task CPUs (1 unless SBATCH_CPUS_PER_TASK or an option below
# says otherwise) and runs that many threads; the thread count never
# changes a count. Other sbatch options come from sbatch's own SBATCH_*
# variables (SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...).
#
# Example: 16 shards of 10^6 cases per test and class, seed 7:
#   SBATCH_PARTITION=batch scripts/campaign.sbatch 16 /shared/rp-c7 --cases 1000000 --seed 7
#
#SBATCH --job-name=rayproof-campaign
#SBATCH --cpus-per-task=1
#SBATCH --output=rayproof-campaign-%A_%a.out
set -euo pipefail

usage() {
  echo "usage: $0 N OUT [campaign options...]  (N shards, reports under OUT)" >&2
  exit 2
}

if [ -z "${SLURM_JOB_ID:-}" ]; then
  # Submitting, outside Slurm.
  [ $# -ge 2 ] || usage
  n=$1 out=$2
  shift 2
  case $n in '' | *[!0-9]* | 0*) echo "$0: N must be a positive integer, not '$n'" >&2; exit 2 ;; esac
  for a in "$@"; do
    case $a in --shard | --shard=* | --out | --out=*)
      echo "$0: $a is set by the script (--shard auto, --out OUT/shard-ID)" >&2; exit 2 ;;
    esac
  done
  if [ -z "${RAYPROOF:-}" ]; then
    RAYPROOF=$(command -v rayproof || echo "$PWD/target/release/rayproof")
  fi
  RAYPROOF=$(realpath "$RAYPROOF")
  [ -x "$RAYPROOF" ] || { echo "$0: no rayproof binary at $RAYPROOF (set RAYPROOF)" >&2; exit 2; }
  mkdir -p "$out"
  out=$(realpath "$out")
  if compgen -G "$out/shard-*" >/dev/null || [ -e "$out/merged" ]; then
    echo "$0: $out already holds a run (shard-*/ or merged/): choose an empty OUT" >&2
    exit 2
  fi
  export RAYPROOF
  array=$(sbatch --parsable --array="0-$((n - 1))" --output="$out/shard-%a.log" \
    "$0" "$out" "$@")
  array=${array%%;*}
  echo "submitted array job $array: $n shards into $out/shard-*"
  wait_flag=()
  [ "${RAYPROOF_SBATCH_WAIT:-0}" = 1 ] && wait_flag=(--wait)
  echo "submitting the merge, after every shard succeeds (afterok:$array)"
  status=0
  merge=$(sbatch --parsable --job-name=rayproof-merge --dependency="afterok:$array" \
    --kill-on-invalid-dep=yes --output="$out/merge.log" "${wait_flag[@]}" "$0" "$out") || status=$?
  if [ ${#wait_flag[@]} -gt 0 ]; then
    echo "merge job ${merge%%;*} ended with status $status: $out/merged, log $out/merge.log"
  else
    echo "submitted merge job ${merge%%;*}: $out/merged, log $out/merge.log"
  fi
  exit "$status"
fi

out=$1
shift
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # One shard: the shard is the task's place in the array.
  threads=()
  case " $* " in *" --threads"*) ;; *) threads=(--threads "${SLURM_CPUS_PER_TASK:-1}") ;; esac
  exec "$RAYPROOF" campaign --shard auto "${threads[@]}" --out "$out/shard-$SLURM_ARRAY_TASK_ID" "$@"
fi
# The merge: campaign merge checks that the reports make one whole campaign.
exec "$RAYPROOF" campaign merge "$out"/shard-*/report.json --out "$out/merged"
