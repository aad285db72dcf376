#!/bin/bash
# A sweep on a real Slurm: this script starts a single-node cluster on this machine (munged
# with a generated key, slurmctld and slurmd from a generated slurm.conf, all under WORK_DIR,
# on ports of their own), submits a 4-run sweep with `gammarl sweep --slurm`, requeues one
# array task mid-run with `scontrol requeue`, waits for the array, and checks that every run
# finished, that the requeued one resumed from its checkpoint, and that every run's
# episodes.csv and updates.csv are byte-identical to the same sweep run locally. It stops the
# daemons it started, by their pid files, however it ends.
#   slurm_sweep.sh GAMMARL_BINARY WORK_DIR
set -u
bin=$1 work=$2
fail() { echo "FAIL: $*"; [ -f "$work/log/slurmctld.log" ] && tail -20 "$work/log/slurmctld.log"; exit 1; }
[ "$(id -u)" = 0 ] || { echo "SKIP: starting munged, slurmctld and slurmd needs root"; exit 77; }
export PATH="$PATH:/usr/sbin:/sbin"
for program in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
  command -v $program > /dev/null ||
    fail "$program is not installed (scripts/setup.sh installs Debian's slurm-wlm and munge)"
done
rm -rf "$work" && mkdir -p "$work"/{munge,state,spool,log} || exit 1
work=$(cd "$work" && pwd)

cleanup() {
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2> /dev/null
  done
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    i=0
    while [ -f "$pidfile" ] && kill -0 "$(cat "$pidfile")" 2> /dev/null && [ $i -lt 100 ]; do
      i=$((i + 1)); sleep 0.1
    done
  done
}
trap cleanup EXIT

# --- a single-node Slurm ---
mungekey -c -k "$work/munge/munge.key" -b 1024 || fail "mungekey"
chmod 600 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/seed" -f || fail "munged did not start"
port=$((20000 + $$ % 20000))  # ports of its own: several copies of this test may run
host=$(hostname)
# cred_expire: a requeued task waits this long before it starts again (default 120 s).
cat > "$work/slurm.conf" << CONF
ClusterName=gammarltest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket,cred_expire=10
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
KillWait=60
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
i=0
until sinfo -h -o %t 2> /dev/null | grep -q idle; do
  i=$((i + 1)); [ $i -lt 300 ] || fail "the node is not idle after 30 s"; sleep 0.1
done

# --- the sweep: 4 tiny PPO runs ---
cp "$(dirname "$0")/../fixtures/tiny_ppo_cartpole.toml" "$work/tiny.toml" || exit 1
cat > "$work/sweep.toml" << 'TOML'
[sweep]
name = "slurmtest"
config = "tiny.toml"
strategies = ["fixed-0.9", "fixed-0.99"]
seeds = [1, 2]
metric = "return"
set = ["run.env_threads=1"]
[scale.quick]
set = ["run.total_steps=40000"]
TOML
"$bin" sweep "$work/sweep.toml" --out "$work/out" --slurm --dry-run > "$work/dry.txt" 2>&1 ||
  fail "--slurm --dry-run: $(cat "$work/dry.txt")"
grep -q -- "--array=0-3" "$work/dry.txt" || fail "the script is not an array of the 4 runs"
[ -d "$work/out/slurm" ] && fail "--dry-run submitted or wrote something"
"$bin" sweep "$work/sweep.toml" --out "$work/out" --slurm --cpus-per-run 1 --max-parallel 2 \
  > "$work/submit.txt" 2>&1 || fail "submission: $(cat "$work/submit.txt")"
job=$(awk '/as Slurm job/ {print $NF}' "$work/submit.txt" | head -1)
[ -n "$job" ] || fail "no job id in: $(cat "$work/submit.txt")"

# Requeue run 0 (fixed-0.9/seed1) once it has a checkpoint and before it has finished.
run0="$work/out/fixed-0.9/seed1"
i=0
until [ -e "$run0/checkpoints/latest" ]; do
  i=$((i + 1)); [ $i -lt 1200 ] || fail "run 0 wrote no checkpoint in 120 s"; sleep 0.1
done
[ -e "$run0/summary.toml" ] && fail "run 0 finished before it could be requeued: make it longer"
scontrol requeue "${job}_0" || fail "scontrol requeue ${job}_0"

i=0
while [ -n "$(squeue -h -j "$job" 2> /dev/null)" ]; do
  i=$((i + 1)); [ $i -lt 3000 ] || fail "the array has not ended after 300 s"; sleep 0.1
done
"$bin" sweep "$work/sweep.toml" --out "$work/out" --status > "$work/status.txt" 2>&1
cat "$work/status.txt"
grep -Eq "^all +4 +0 +0 +0 +0 +0$" "$work/status.txt" || fail "--status does not show 4 done"
[ "$(find "$work/out" -name summary.toml | wc -l)" -eq 4 ] || fail "not every run finished"
[ "$(grep -c "run index 0 only" "$work/out/slurm/${job}_0.out")" -ge 2 ] ||
  fail "task 0 did not run again after the requeue: $(cat "$work/out/slurm/${job}_0.out")"
grep -q "^resuming .* from its last checkpoint" "$run0/train.log" ||
  fail "run 0 did not resume from its checkpoint: $(cat "$run0/train.log")"

# The same sweep run here, in one go: the same bytes.
"$bin" sweep "$work/sweep.toml" --out "$work/local" --jobs 2 > "$work/local.txt" 2>&1 ||
  fail "the local sweep: $(cat "$work/local.txt")"
for run in fixed-0.9/seed1 fixed-0.9/seed2 fixed-0.99/seed1 fixed-0.99/seed2; do
  for file in episodes.csv updates.csv; do
    cmp -s "$work/out/$run/$file" "$work/local/$run/$file" ||
      fail "$run/$file differs between the Slurm sweep and the local one"
  done
done
echo "ok"
