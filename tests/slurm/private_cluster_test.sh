#!/usr/bin/env bash
# `crashreel study --slurm` on a private single-node Slurm cluster on localhost (Debian's
# slurmctld, slurmd, slurm-client and munge; `tools/bootstrap --packages slurm`): munged,
# slurmctld and slurmd started as root with a generated slurm.conf in a temporary folder (own
# ports, state, spool and munge socket; nothing of the system's configuration is used), a small
# study submitted as a job array of two tasks and a dependent collect job, and its tables
# compared with the same study run locally. Exit 77 (ctest: skipped) with a message where it
# cannot run: not root, or the Slurm/munge programs missing.
#   tests/slurm/private_cluster_test.sh CRASHREEL_BINARY
set -uo pipefail
crashreel=$(realpath "$1")
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root (slurmd and munged run as root here)"
for p in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null || skip "$p not found (tools/bootstrap --packages slurm installs it)"
done
tmp=$(mktemp -d /tmp/crashreel-slurm.XXXXXX)
chmod 0755 "$tmp"
started=()
cleanup() {
  # Only the daemons this test started, by their pid files.
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 1
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$tmp"/log/*.log "$tmp"/cluster/slurm/*.log; do
    [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
  done
  exit 1
}
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log"
mkdir -m 0711 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 0400 "$tmp/munge/munge.key"
munged -f --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/seed" \
  --log-file="$tmp/log/munged.log" || fail "munged did not start"
host=$(hostname -s)
port=$((20000 + ($$ % 10000) * 2))
cat > "$tmp/slurm.conf" <<CONF
ClusterName=crashreel-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N "$host" || fail "slurmd did not start"
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t | grep -q idle || fail "the node did not come up: $(sinfo 2>&1)"

# Four variants; variant 2's pulse rises past its end (a refused combination: recorded).
cat > "$tmp/base.yaml" <<YAML
pulse: { triangle: { peak_g: 16.9, rise_ms: 80, duration_ms: 160 } }
initial_speed_ft_s: 44
duration_ms: 150
occupant: hybrid2-50th
restraint: lap
ahead:
  kind: bulkhead
  row_pitch_in: 35
  contact: { law: exponential, A_lb: 720, B_per_in: 0.71, C0_lb_s_in: 1.0 }
YAML
cat > "$tmp/study.yaml" <<YAML
base: base.yaml
combine: zip
vary:
  ahead.contact.A_lb: [540, 720, 900, 1080]
  pulse.triangle.rise_ms: [80, 80, 120, 80]
  pulse.triangle.duration_ms: [160, 160, 100, 160]
results: [far.hic, hic36.hic, head_strike.t, head_strike.max_deflection_in]
plots:
  - { x: ahead.contact.A_lb, y: far.hic }
YAML
"$crashreel" study "$tmp/study.yaml" -o "$tmp/local" -j 2 --quiet >/dev/null ||
  fail "the local run failed"
"$crashreel" study "$tmp/study.yaml" -o "$tmp/cluster" --slurm --chunk 3 --max-running 2 \
  --time 00:10:00 || fail "the submission failed"
for _ in $(seq 600); do
  [ -f "$tmp/cluster/study.json" ] && [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
[ -f "$tmp/cluster/study.csv" ] || fail "no study.csv after 600 s"
cmp "$tmp/local/study.csv" "$tmp/cluster/study.csv" || fail "study.csv differs from the local run's"
cmp "$tmp/local/study.json" "$tmp/cluster/study.json" || fail "study.json differs"
[ -f "$tmp/cluster/slurm/task-0.log" ] && [ -f "$tmp/cluster/slurm/task-1.log" ] ||
  fail "the array did not run two tasks"
grep -q '4 variants, 3 ok, 1 failed' "$tmp/cluster/slurm/collect.log" || fail "collect.log"
echo "PASS: the Slurm job array's tables equal the local run's"
