#!/bin/bash
# The decisive reproduction (issue 14) end to end, resumable: the three sweeps in seed blocks
# of 2 (every strategy for the seeds done so far; finished runs are skipped), then the report
# and the claims. Run it again after an interruption: it continues where it stopped.
# Finished runs are saved to docs/results/paper-decisive/data (scripts/decisive_data.sh) after
# every seed block and restored from there first, so a new machine continues the study too;
# when the sweep is stopped (Ctrl-C), the stopped runs are saved with their checkpoints.
#   scripts/decisive.sh [BINARY] [OUT]     defaults: build/gammarl, runs/paper-decisive
#   GAMMARL_JOBS=2 (parallel trainings), GAMMARL_NICE=19 (niceness of the sweeps)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/gammarl} out=${2:-runs/paper-decisive}
jobs=${GAMMARL_JOBS:-$(nproc)} niceness=${GAMMARL_NICE:-19}
scripts/decisive_data.sh restore "$out"
for experiment in tetris reach-episodic reach-continuing; do
  for last in 2 4 6 8 10; do
    rc=0
    nice -n "$niceness" "$bin" sweep "configs/paper/decisive-$experiment.toml" --scale decisive \
      --seeds "1-$last" --jobs "$jobs" --out "$out/$experiment" || rc=$?
    GAMMARL_BINARY=$bin scripts/decisive_data.sh save "$out"
    # Stopped (Ctrl-C, or SIGINT to the sweep): keep the stopped runs' checkpoints too.
    [ $rc -ne 130 ] || scripts/decisive_data.sh partial "$out"
    [ $rc -eq 0 ] || exit $rc
  done
done
"$bin" report "$out" --out docs/results/paper-decisive
for experiment in tetris reach-episodic reach-continuing; do
  /usr/bin/python3 scripts/claims.py "$experiment" "$out/$experiment" "docs/results/paper-decisive/$experiment"
done
