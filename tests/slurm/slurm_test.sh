#!/usr/bin/env bash
# A real Slurm test: installs Debian's slurm-wlm and munge when absent, starts a single-node Slurm on
# localhost (state under a temporary directory), submits tools/slurm's array script for a small batch,
# waits for the merge job, checks that the merged batch equals a local unsharded run byte for byte,
# and stops the daemons it started. Exit 77 (skipped) when it cannot run here (not root, or slurmd
# cannot start).
# Usage: slurm_test.sh EYECATCH_BIN SOURCE_DIR
set -euo pipefail
bin=$(realpath "$1"); src=$(realpath "$2")
scene="$src/tests/data/small_batch.yaml"
trials=4; shards=2

if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then echo "slurm-wlm/munge missing and not root: skipped"; exit 77; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge >/dev/null ||
    { DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null && \
      DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge >/dev/null; }
fi
[ "$(id -u)" -eq 0 ] || { echo "the daemons need root: skipped"; exit 77; }

tmp=$(mktemp -d /tmp/eyecatch-slurm.XXXXXX)
started=()
cleanup() {
  for pid in "${started[@]}"; do kill "$pid" 2>/dev/null || true; done
  sleep 1
  for pid in "${started[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT

# munge: a key, and munged as the munge user (reused when one already runs).
if [ ! -s /etc/munge/munge.key ]; then
  mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null || dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 2>/dev/null
  chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
fi
mkdir -p /run/munge /var/log/munge /var/lib/munge; chown munge:munge /run/munge /var/log/munge /var/lib/munge
if ! pgrep -x munged >/dev/null; then
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do pgrep -x munged >/dev/null && break; sleep 0.1; done
  started+=("$(pgrep -x munged)")
fi

port=$((20000 + RANDOM % 20000))
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/out"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=eyecatch-test
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -i -f "$SLURM_CONF" && started+=("$(cat "$tmp/slurmctld.pid" 2>/dev/null || pgrep -n slurmctld)")
sleep 1
# slurmd needs a cgroup filesystem (absent in a bare chroot or some containers): without it, skip.
if ! slurmd -N localhost -f "$SLURM_CONF"; then
  echo "slurmd cannot start on this machine: skipped"; tail -3 "$tmp/slurmd.log" 2>/dev/null; exit 77
fi
sleep 1
started+=("$(cat "$tmp/slurmd.pid" 2>/dev/null || pgrep -n slurmd)")
# Every client call is bounded: a broken munge or controller fails the test instead of hanging it.
for _ in $(seq 100); do
  timeout 5 sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 0.2
done
if ! timeout 5 sinfo -h -o %T 2>/dev/null | grep -q idle && grep -q "slurmd initialization failed" "$tmp/slurmd.log" 2>/dev/null; then
  echo "slurmd cannot start on this machine: skipped"; grep error "$tmp/slurmd.log" | tail -3; exit 77
fi
timeout 5 sinfo -h -o %T | grep -q idle || { echo "the node did not come up"; cat "$tmp/slurmctld.log" "$tmp/slurmd.log" | tail -30; exit 1; }

# Extra arguments with spaces (inline YAML) must reach every task intact.
vary='{flight_time_s: [1.1, 1.3]}'
EYECATCH_BIN="$bin" "$src/tools/slurm/submit" "$scene" "$trials" "$shards" "$tmp/out/cluster" --vary "$vary"
for _ in $(seq 1200); do
  queue=$(timeout 10 squeue -h -o "%i %T %r" 2>/dev/null) || queue="(squeue failed)"
  [ -z "$queue" ] && break
  if grep -q DependencyNeverSatisfied <<<"$queue"; then echo "a shard failed:"; tail -5 "$tmp/out/cluster/logs/"*.out; exit 1; fi
  sleep 0.5
done
[ -f "$tmp/out/cluster/merged/manifest.json" ] || {
  echo "no merged batch"; squeue; tail -20 "$tmp/out/cluster/logs/"*.out "$tmp/slurmctld.log"; exit 1; }

"$bin" batch "$scene" --trials "$trials" --jobs 2 --out "$tmp/out/local" --quiet --no-plots --vary "$vary" >/dev/null
if diff -r -x timing.json "$tmp/out/local" "$tmp/out/cluster/merged" >/dev/null; then
  echo "Slurm array ($shards shards) + merge == local unsharded batch, byte for byte"
else
  diff -r -x timing.json "$tmp/out/local" "$tmp/out/cluster/merged" | head -20
  exit 1
fi
