#!/bin/bash
# The decisive reproduction (issue 14) end to end, resumable: the three sweeps in seed blocks
# of 2 (every strategy for the seeds done so far; finished runs are skipped); after each
# experiment's last block, the report and the claims of the experiments complete so far. Run it
# again after an interruption: it continues where it stopped.
# Finished runs are saved to RESULTS/data (scripts/decisive_data.sh) after every seed block
# and restored from there first, so a new machine continues the study too; when the sweep is
# stopped (Ctrl-C), the stopped runs are saved with their checkpoints.
#   scripts/decisive.sh [BINARY] [OUT] [RESULTS]
#       defaults: build/gammarl, runs/paper-decisive, docs/results/paper-decisive
#   GAMMARL_JOBS=2 (parallel trainings), GAMMARL_NICE=19 (niceness of the sweeps),
#   GAMMARL_SCALE=decisive, GAMMARL_BLOCKS="2 4 6 8 10" (the last seed of each block):
#   GAMMARL_SCALE=smoke GAMMARL_BLOCKS=2 checks the whole of it in minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/gammarl} out=${2:-runs/paper-decisive} results=${3:-docs/results/paper-decisive}
jobs=${GAMMARL_JOBS:-$(nproc)} niceness=${GAMMARL_NICE:-19}
scale=${GAMMARL_SCALE:-decisive} blocks=${GAMMARL_BLOCKS:-2 4 6 8 10}
experiments=(tetris reach-episodic reach-continuing)
# oneDNN (LibTorch's convolutions) picks its kernels by the CPU's vector ISA, and its AVX-512
# kernels round differently from its AVX2 ones: capped at AVX2, the study trains the same bytes
# on an AVX-512 machine as on the AVX2-only ones that ran most of it (measured: the study's
# README). Set ONEDNN_MAX_CPU_ISA to override.
export ONEDNN_MAX_CPU_ISA=${ONEDNN_MAX_CPU_ISA:-AVX2}
# The committed data is the decisive scale's alone: a smoke check writes elsewhere.
if [ "$scale" != decisive ] && [ $# -lt 3 ]; then
  echo "decisive.sh: GAMMARL_SCALE=$scale needs OUT and RESULTS folders of its own" \
       "(the defaults hold the decisive study's runs)" >&2
  exit 2
fi
# One seed block of one experiment. SIGTERM to this script (`kill`, `timeout`, a batch
# system's stop; Ctrl-C in a terminal too) is passed to the sweep, which checkpoints its
# trainings and exits 130 (a background job started by a non-interactive shell ignores SIGINT),
# and this script goes on to save what they did: a shell killed while it waits saves nothing.
sweep() {  # sweep EXPERIMENT LAST_SEED
  nice -n "$niceness" "$bin" sweep "configs/paper/decisive-$1.toml" --scale "$scale" \
    --seeds "1-$2" --jobs "$jobs" --out "$out/$1" &
  local pid=$! code=0
  # TERM, not INT: a background job's INT is ignored until the sweep installs its handler, and
  # TERM before that ends a sweep that has started nothing yet.
  trap 'kill -TERM $pid 2> /dev/null || true' INT TERM
  while :; do
    code=0
    wait $pid || code=$?
    kill -0 $pid 2> /dev/null || break  # else a trapped signal interrupted the wait
  done
  trap - INT TERM
  return $code
}

# The report and the claims of the experiments whose sweeps are complete: `gammarl report` reads
# a folder of sweeps, so it gets one holding links to those alone (a sweep in progress would
# enter it half done), then report.md gets each experiment's claims and verdicts.
report() {  # report EXPERIMENT...
  local complete e
  complete=$(mktemp -d)
  for e in "$@"; do ln -s "$(realpath "$out/$e")" "$complete/$e"; done
  "$bin" report "$complete" --out "$results"
  rm -r "$complete"
  for e in "$@"; do
    /usr/bin/python3 scripts/claims.py "$e" "$out/$e" "$results/decisive-$e"
  done
  {
    echo
    echo "# The seed's claims, one verdict each (scripts/claims.py)"
    for e in "$@"; do
      echo
      sed "s|(forest.png)|(decisive-$e/forest.png)|" "$results/decisive-$e/claims.md"
    done
  } >> "$results/report.md"
  echo "report: $results/report.md ($*)"
}

scripts/decisive_data.sh restore "$out" "$results/data"
# The binary must train as the one that ran the saved runs did (byte for byte), or the study
# would mix two trainers.
GAMMARL_BINARY=$bin scripts/decisive_data.sh check "$out"
completed=()
for experiment in "${experiments[@]}"; do
  for last in $blocks; do
    rc=0 started=$(date -u +%FT%TZ)
    sweep "$experiment" "$last" || rc=$?
    scripts/decisive_data.sh save "$out" "$results/data"
    # The study's wall time, machine by machine (committed with the data): one row per sweep call.
    log="$results/data/sweeps.csv"
    mkdir -p "$results/data"
    [ -e "$log" ] || echo "started,ended,experiment,seeds,jobs,exit,finished_runs,cores,cpu,isa" > "$log"
    finished=$({ find "$out/$experiment" -name summary.toml 2> /dev/null || true; } | wc -l)
    # The machine may matter: the same seed has rounded differently on two machines.
    cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1 | tr -d ',')
    isa=avx2; grep -qw avx512f /proc/cpuinfo && isa=avx512
    [ "$isa" = avx512 ] && isa="avx512 (oneDNN max $ONEDNN_MAX_CPU_ISA)"
    echo "$started,$(date -u +%FT%TZ),$experiment,1-$last,$jobs,$rc,$finished,$(nproc),$cpu,$isa" >> "$log"
    # A diverged run (exit 3) is a result: it is recorded (sweep_timing.csv, train.log), left
    # out of the report's finished runs, and the study goes on.
    [ $rc -eq 3 ] && echo "decisive.sh: a run diverged in $experiment (seeds 1-$last); going on" >&2
    if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then
      # Stopped (Ctrl-C, SIGINT to the sweep) or failed: keep the stopped runs' checkpoints too.
      scripts/decisive_data.sh partial "$out" "$results/data" || true
      exit $rc
    fi
  done
  completed+=("$experiment")
  report "${completed[@]}"
done
