#!/usr/bin/env bash
# `itags experiment --slurm` against a real Slurm: installs Debian's
# slurm-wlm and munge when absent, starts munged, slurmctld and slurmd on
# this machine, submits the generated job array (3 shards over 6 problems x
# 2 configurations) with its merge, and checks that the merged records are
# a local unsharded run's (timings aside). Stops the daemons it started.
#
# Needs root (to install and run the daemons). Under CI (CI=true) every
# failure is a failure; elsewhere, without root, it skips and says why.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" != 0 ]; then
  if [ "${CI:-}" = true ]; then
    echo "slurm test: CI runs as root, but this is uid $(id -u)" >&2
    exit 1
  fi
  echo "slurm test: skipped (needs root to install and start Slurm; run it as root, or in CI)"
  exit 0
fi

if ! command -v sbatch >/dev/null || ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm test: installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null
  apt-get install -y -q slurm-wlm munge >/dev/null
fi

work=$(mktemp -d /tmp/itags-slurm.XXXXXX)
started=()
cleanup() {
  for pid in "${started[@]}"; do kill "$pid" 2>/dev/null || true; done
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT

# munge: the authentication every Slurm daemon and command uses.
if ! munge -n >/dev/null 2>&1 || ! munge -n | unmunge >/dev/null 2>&1; then
  [ -s /etc/munge/munge.key ] || dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  runuser -u munge -- /usr/sbin/munged --force
  sleep 1
  started+=("$(cat /run/munge/munged.pid)")
fi
munge -n | unmunge >/dev/null

host=$(hostname)
memory=$(( $(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p') * 3 / 4 ))
cpus=$(nproc)
mkdir -p "$work"/{state,spool,log}
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=itags-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF"
sleep 1
started+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
sleep 1
started+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t | grep -q idle || { echo "slurm test: the node did not come up" >&2; cat "$work"/log/*.log >&2; exit 1; }

# The experiment: locally, then as a job array.
cargo build -q -p itags-cli
itags="$(cargo metadata -q --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')/debug/itags"
"$itags" generate icra2021 --count 6 --robots 6..8 --tasks 12..16 --out-dir "$work/problems" >/dev/null
options=(custom --config itags:0.5 --config sequential --problems "$work/problems" --time-limit 20 --memory-limit 256MiB)
"$itags" experiment "${options[@]}" -o "$work/local.jsonl" 2>/dev/null
"$itags" experiment "${options[@]}" -o "$work/merged.jsonl" --slurm "$work/cluster" --shards 3 2>/dev/null
bash "$work/cluster/submit.sh"
for _ in $(seq 300); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
if [ -n "$(squeue -h)" ]; then
  echo "slurm test: jobs still queued after 300 s" >&2
  squeue >&2; cat "$work"/log/*.log "$work"/cluster/logs/*.log >&2 || true
  exit 1
fi
[ -s "$work/merged.jsonl" ] || { echo "slurm test: no merged results" >&2; cat "$work"/cluster/logs/*.log >&2 || true; exit 1; }

python3 - "$work/local.jsonl" "$work/merged.jsonl" <<'EOF'
import json, sys
def runs(path):
    rows = [json.loads(l) for l in open(path)]
    return sorted((r["problem"], r["config"], r["status"], r.get("makespan")) for r in rows)
local, merged = runs(sys.argv[1]), runs(sys.argv[2])
assert len(local) == 12, f"local run has {len(local)} records, not 12"
assert merged == local, f"merged {merged} != local {local}"
print(f"slurm test: 3 shards as a Slurm job array, merged: the same {len(merged)} runs as a local run")
EOF
