#!/usr/bin/env bash
# The Slurm path tested on a real single-node Slurm: installs Debian's
# slurm-wlm and munge, writes a one-node slurm.conf, starts munged,
# slurmctld and slurmd, then runs scripts/campaign.sbatch (an array of N
# shards, `campaign --shard auto`, then the dependent `campaign merge`) and
# checks that the merged report is the unsharded run's
# (`campaign --shard 0/1`, same cases and seed):
#   * report.json equal once `shards` and the timings' `seconds` are
#     dropped (everything else, every count, histogram, sample, failure and
#     the timings' query counts, must match);
#   * cases/ (the worst cases of every cell) byte for byte;
#   * report.md equal but for the shards named and the seconds and rates
#     of the throughput table.
# It also runs `cases --shard auto` as an array whose IDs neither start at
# 0 nor step by 1 (--array=1-7:2), whose tasks' lines must be the
# unsharded `cases` output, and checks that an unevenly spaced array
# (--array=1,2,5) is refused.
#
#   scripts/slurm-test.sh [N] [CASES]      (default 4 shards, 200 cases)
#
# As root on Debian (bookworm), for a test machine or a container: no
# systemd and no cgroups needed (proctrack/linuxproc, task/none). It
# refuses to overwrite a slurm.conf it did not write, and stops the
# daemons it started when it ends. RAYPROOF names the binary (default
# target/release/rayproof); WORK the scratch folder (default
# target/slurm-test, emptied first).
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-4}
cases=${2:-200}
RAYPROOF=$(realpath "${RAYPROOF:-target/release/rayproof}")
work=${WORK:-target/slurm-test}
conf=/etc/slurm/slurm.conf
marker="# written by rayproof scripts/slurm-test.sh"
SECONDS=0
step() { printf '\n=== %s (%ss)\n' "$*" "$SECONDS"; }
fail() { echo "slurm-test: FAIL: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || fail "run as root (it installs packages and starts daemons)"
[ -x "$RAYPROOF" ] || fail "no rayproof binary at $RAYPROOF (cargo build --release, or set RAYPROOF)"
command -v apt-get >/dev/null || fail "needs Debian's apt-get"

step "install slurm-wlm and munge"
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
  ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  # No daemon is started by the packages' scripts (no init here): this
  # script starts them with its own configuration.
  policy=/usr/sbin/policy-rc.d
  made_policy=
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' > "$policy" && chmod +x "$policy" && made_policy=1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurm-wlm munge > /tmp/slurm-test-apt.log 2>&1 || { tail -n 30 /tmp/slurm-test-apt.log >&2; fail "apt-get install"; }
  [ -n "$made_policy" ] && rm -f "$policy"
fi
slurmctld -V

step "configure and start munged, slurmctld, slurmd"
started=()
# Stops the daemons this script started, newest first (munged last: the
# others use it), and waits until each has exited, so that a next run or
# the next CI step finds none half stopped.
cleanup() {
  local i pid
  for ((i = ${#started[@]} - 1; i >= 0; i--)); do
    [ -s "${started[i]}" ] || continue
    pid=$(cat "${started[i]}")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
trap cleanup EXIT
if [ ! -s /etc/munge/munge.key ]; then
  mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null ||
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
chmod 0400 /etc/munge/munge.key
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  runuser -u munge -- munged
  started+=(/run/munge/munged.pid)
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge | grep -q 'STATUS: *Success' || fail "munged does not answer"

if [ -e "$conf" ] && ! grep -qxF "$marker" "$conf"; then
  fail "$conf exists and is not this script's: not overwriting a real cluster's configuration"
fi
host=$(hostname -s)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat > "$conf" <<EOF
$marker
ClusterName=rayproof-test
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
SlurmUser=root
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
if ! scontrol ping 2>/dev/null | grep -q 'UP'; then
  slurmctld -c
  started+=(/run/slurmctld.pid)
fi
if ! pgrep -x slurmd >/dev/null; then
  slurmd
  started+=(/run/slurmd.pid)
fi
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
sinfo
[ "$state" = idle ] || { tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2; fail "the node is '$state', not idle"; }

rm -rf "$work" && mkdir -p "$work"
work=$(realpath "$work")

step "campaign: an array of $n shards ($cases cases per test and class) and the dependent merge"
t0=$SECONDS
RAYPROOF="$RAYPROOF" RAYPROOF_SBATCH_WAIT=1 scripts/campaign.sbatch "$n" "$work/slurm" --cases "$cases" ||
  { tail -n 20 "$work"/slurm/*.log >&2; fail "the Slurm campaign or its merge failed"; }
echo "array and merge: $((SECONDS - t0)) s"
grep -h 'shard auto' "$work"/slurm/shard-*.log

step "the unsharded run (--shard 0/1) to compare with"
"$RAYPROOF" campaign --shard 0/1 --cases "$cases" --out "$work/whole" > /dev/null

step "merged == unsharded"
python3 - "$work/slurm/merged" "$work/whole" "$n" <<'EOF'
import json, re, sys
merged, whole, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
def report(d):
    r = json.load(open(f"{d}/report.json"))
    shards = r.pop("shards")
    for t in r["timing"].values():
        t.pop("seconds")
    return shards, r
def markdown(d):
    text = open(f"{d}/report.md").read()
    text = re.sub(r"shards [^;]*;", "shards …;", text)
    # The throughput rows: | test | queries | seconds | queries/s |
    return re.sub(r"^(\| \w+ \| \d+ \|) [\d.]+ \| \d+ \|$", r"\1 … | … |", text, flags=re.M)
ms, m = report(merged)
ws, w = report(whole)
assert ms == [f"{k}/{n}" for k in range(n)], f"merged shards {ms}"
assert ws == ["0/1"], ws
assert m == w, "report.json differs: " + ", ".join(k for k in w if m.get(k) != w.get(k))
assert markdown(merged) == markdown(whole), "report.md differs"
cells = len(w["cells"])
queries = sum(t["queries"] for t in w["timing"].values())
print(f"report.json equal (shards {', '.join(ms)} vs 0/1; {cells} cells, {queries} queries); report.md equal but for shards and timings")
EOF
diff -r "$work/slurm/merged/cases" "$work/whole/cases" || fail "cases/ differ"
echo "cases/ identical: $(ls "$work/whole/cases" | wc -l) files"

step "cases --shard auto on --array=1-7:2 (IDs 1, 3, 5, 7) equal the unsharded cases"
export RAYPROOF
# --wait: sbatch returns when the array is done.
sbatch --wait --array=1-7:2 --output="$work/cases-%a.log" --wrap \
  'env | grep "^SLURM_ARRAY_TASK_" | sort | tr "\n" " " >&2; echo >&2; "$RAYPROOF" cases --shard auto --tests slab,barycentric --count 40 --out "'"$work"'/cases-$SLURM_ARRAY_TASK_ID.jsonl"' \
  > /dev/null
cat "$work"/cases-*.log
"$RAYPROOF" cases --tests slab,barycentric --count 40 --out "$work/cases-whole.jsonl" 2> /dev/null
cmp <(sort "$work"/cases-[1357].jsonl) <(sort "$work/cases-whole.jsonl") ||
  fail "the shards' cases are not the unsharded ones"
echo "4 shards' $(cat "$work"/cases-[1357].jsonl | wc -l) lines = the unsharded $(wc -l < "$work/cases-whole.jsonl")"

step "an unevenly spaced array (--array=1,2,5) is refused"
sbatch --wait --array=1,2,5 --output="$work/uneven-%a.log" --wrap \
  '"$RAYPROOF" cases --shard auto --count 1' > /dev/null 2>&1 || true
grep -h 'not evenly spaced' "$work"/uneven-*.log | head -n 1 ||
  { cat "$work"/uneven-*.log >&2; fail "--array=1,2,5 was not refused"; }
if grep -l '"query"' "$work"/uneven-*.log; then fail "a task of --array=1,2,5 wrote cases"; fi

step "done: Slurm path passed in ${SECONDS} s (install included)"
