#!/usr/bin/env bash
# `walkex sweep submit --slurm` end to end on a one-node Slurm cluster started here: munged,
# slurmctld and slurmd on localhost, with a generated slurm.conf in a temporary folder (as root).
# The merged result of the job array must equal a local run of the same sweep, timing aside.
# Exit 77 (ctest: skipped) with one line where the cluster cannot start.
set -uo pipefail
walkex="$1"
sweep="$2"
skip() { echo "sweep.slurm_one_node: skipped: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root to start munged, slurmctld and slurmd"
for p in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" > /dev/null || [ -x "/usr/sbin/$p" ] || skip "$p not installed (scripts/install-deps installs slurm-wlm and munge)"
done
PATH="/usr/sbin:$PATH"
t="$(mktemp -d /tmp/walkex-slurm.XXXXXX)"
pids=()
cleanup() {
  set +e
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2> /dev/null; done
  rm -rf "$t"
}
trap cleanup EXIT
mkdir -p "$t/state" "$t/spool" "$t/munge"
head -c 1024 /dev/urandom > "$t/munge/munge.key"
chmod 700 "$t/munge"; chmod 400 "$t/munge/munge.key"
munged --force --foreground --key-file="$t/munge/munge.key" --socket="$t/munge/munge.sock" \
  --pid-file="$t/munge/munged.pid" --log-file="$t/munge/munged.log" --seed-file="$t/munge/seed" \
  > "$t/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$t/munge/munge.sock" ] && break; sleep 0.1; done
[ -S "$t/munge/munge.sock" ] || skip "munged did not start: $(tail -1 "$t/munge/munged.log" 2> /dev/null)"
port=$((17000 + $$ % 2000))
cat > "$t/slurm.conf" << CONF
ClusterName=walkextest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$t/munge/munge.sock
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost CPUs=$(nproc) State=UNKNOWN
PartitionName=walkex Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$t/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > "$t/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" > "$t/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %t 2> /dev/null | grep -q idle && break
  sleep 0.2
done
sinfo -h -o %t 2> /dev/null | grep -q idle ||
  skip "the one-node cluster did not come up: $(tail -1 "$t/slurmctld.log" 2> /dev/null) $(tail -1 "$t/slurmd.log" 2> /dev/null)"

# The cluster is up: from here on a failure is the test's.
set -e
out="$t/out"
submitted="$("$walkex" sweep submit "$sweep" --slurm --shards 2 --cpus-per-task 1 --out "$out")"
echo "$submitted"
jobs="$(echo "$submitted" | sed -n 's/.*job array \([0-9]*\).*as job \([0-9]*\).*/\1,\2/p')"
[ -n "$jobs" ] || { echo "no job ids in: $submitted"; exit 1; }
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$jobs" 2> /dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$jobs" 2> /dev/null)" ] || { echo "jobs $jobs still queued"; squeue; exit 1; }
[ -f "$out/sweep.json" ] || { echo "no merged sweep.json"; cat "$out"/slurm/*.log; exit 1; }
"$walkex" sweep "$sweep" -j 2 --progress none --out "$t/local" > /dev/null
/usr/bin/python3 - "$out/sweep.json" "$t/local/sweep.json" << 'PY'
import json, sys
def records(path):
    s = json.load(open(path))
    out = []
    for r in s["samples"]:
        r = {k: v for k, v in r.items() if k not in ("wall_s", "work_s", "settle_s", "run_dir", "replay")}
        r["metrics"] = {k: v for k, v in r["metrics"].items()
                        if "tick_" not in k and k != "realtime_factor" and "wall_s" not in k}
        out.append(r)
    return s, out
(merged, a), (local, b) = records(sys.argv[1]), records(sys.argv[2])
assert len(a) == merged["sweep"]["total"], f"{len(a)} of {merged['sweep']['total']} samples merged"
assert a == b, "the Slurm sweep's samples differ from the local sweep's"
assert merged["pass"] == local["pass"]
assert len(merged["provenance"]["merged_from"]) == 2
print(f"sweep.slurm_one_node: {len(a)} samples over 2 array tasks, merged, equal to the local sweep")
PY
