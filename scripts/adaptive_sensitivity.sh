#!/usr/bin/env bash
# The adaptive discount's c-sensitivity study (docs/results/adaptive-sensitivity/): where
# gamma freezes, and when, against the step size c, on Tetris and reach-continuing at the
# quick budget, 8 seeds, the separate (probe) critic; arm "bare" is the default rule
# (warm-up 10, min_z 0), arm "z2" adds min_z = 2. Every run stops at the freeze
# (run.stop_at_freeze: the updates up to it are exactly the full run's), so the study costs
# a fraction of full runs. Resumable: finished runs are skipped, stopped ones resumed.
#   scripts/adaptive_sensitivity.sh [OUT=runs/adaptive-sensitivity] [JOBS=2]
#   then: python3 scripts/plot_sensitivity.py OUT docs/results/adaptive-sensitivity
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/adaptive-sensitivity}
jobs=${2:-2}
bin=${GAMMARL_BIN:-build/gammarl}
plan=$(mktemp)
# The cells, in the order they run: the default rule's arm ("bare") on both tasks, then the
# min_z arm, its fast cells first. reach-continuing at the quick budget has 100 iterations,
# about 89 of them compared (learning starts, warm-up): c <= 0.005 moves the bounds by at
# most 0.45 < 0.49, so those cells cannot freeze and are not run.
cells="tetris:bare:0.002 tetris:bare:0.005 tetris:bare:0.01 tetris:bare:0.02
reach-continuing:bare:0.01 reach-continuing:bare:0.02
tetris:z2:0.02 tetris:z2:0.01 reach-continuing:z2:0.02 reach-continuing:z2:0.01
tetris:z2:0.005 tetris:z2:0.002"
for cell in $cells; do
  IFS=: read -r task arm c <<< "$cell"
  z=0; [ $arm = z2 ] && z=2
  case $task in
    tetris) base=configs/ppo/tetris.toml
            sets="run.total_steps=300000 discount.epoch_steps=3000" ;;
    reach-continuing) base=configs/sac/reach_continuing.toml
            sets="run.total_steps=100000 discount.epoch_steps=1000" ;;
  esac
  for seed in 1 2 3 4 5 6 7 8; do
    echo "$task $base $arm $z $c $seed $sets" >> "$plan"
  done
done
run_one() {
  local task=$1 base=$2 arm=$3 z=$4 c=$5 seed=$6; shift 6
  local dir=$OUT/$task/$arm-c$c/seed$seed
  [ -f "$dir/summary.toml" ] && return 0
  if [ -f "$dir/config.toml" ] && ls "$dir"/checkpoints/* >/dev/null 2>&1; then
    $BIN train --resume "$dir" --quiet > "$dir/train.log" 2>&1 || echo "failed: $dir"
    return 0
  fi
  rm -rf "$dir"; mkdir -p "$dir"
  local args=()
  for s in "$@" run.env_threads=1 run.stop_at_freeze=true discount.kind=adaptive \
           discount.critic=separate discount.step=$c discount.min_z=$z; do
    args+=(--set "$s")
  done
  $BIN train --config "$base" "${args[@]}" --seed "$seed" --out "$dir" --quiet \
    > "$dir.log" 2>&1 && mv "$dir.log" "$dir/train.log" || echo "failed: $dir"
  echo "done: $dir"
}
export -f run_one
export OUT=$out BIN=$bin
xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _ < "$plan"
rm -f "$plan"
