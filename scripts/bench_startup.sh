#!/usr/bin/env bash
# Start-up of the gammarl command line (issue 39): the median wall time of each command line
# over N runs, with the floor (a process that does nothing, /bin/true) measured in the same
# run, interleaved, so the ratios hold on a noisy machine. For --help, --version and envs
# also the whole program (GAMMARL_CLI_LIBRARY forces libgammarl_cli.so); for the trainings
# also the same with LibTorch loaded at start (LD_PRELOAD of libgammarl_torch.so), as every
# command loaded it before LibTorch was loaded on demand (docs/architecture.md).
#   scripts/bench_startup.sh [BUILD_DIR] [N]
set -euo pipefail
build=${1:-build} n=${2:-21}
src=$(cd "$(dirname "$0")/.." && pwd)
bin=$build/gammarl
whole=$(cd "$build" && pwd)/libgammarl_cli.so
torch=$(cd "$build" && pwd)/libgammarl_torch.so
scratch=$(mktemp -d /tmp/gammarl-startup.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
median_ms() {  # median_ms CMD...: the median over n runs, in milliseconds
  local times=()
  for _ in $(seq "$n"); do
    local t0 t1
    rm -rf "$scratch/run"
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1 || true
    t1=$(date +%s%N)
    times+=($(( (t1 - t0) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v n="$n" 'NR == int((n + 1) / 2) { printf "%.1f", $1 / 1000 }'
}
echo "gammarl $(git -C "$src" describe --always --dirty); $(lscpu | sed -n 's/^Model name: *//p')"
echo "OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-unset} OPENBLAS_L2_SIZE=${OPENBLAS_L2_SIZE:-unset}"
floor=$(median_ms /bin/true)
printf '%-34s %10s %12s %22s\n' "command" "median ms" "minus floor" "whole / with LibTorch"
printf '%-34s %10s\n' "/bin/true (the floor)" "$floor"
for args in "--version" "--help" "envs" "envs reach-episodic"; do
  # shellcheck disable=SC2086
  lite=$(median_ms "$bin" $args)
  # shellcheck disable=SC2086
  heavy=$(median_ms env GAMMARL_CLI_LIBRARY="$whole" "$bin" $args)
  printf '%-34s %10s %12.1f %16s ms (%.1fx)\n' "gammarl $args" "$lite" "$(echo "$lite - $floor" | bc)" \
    "$heavy" "$(echo "$heavy / $lite" | bc -l)"
done
# Whole trainings of one update (SAC: 1 step; PPO: a 2-step rollout): launch, config, run
# folder, the update, checkpoint, summary.
sac=(train --config "$src/configs/sac/pendulum.toml" --set run.total_steps=1 --set sac.adapt_every=1
     --set sac.learning_starts=0 --set sac.batch_size=1 --set 'sac.hidden=[64,64]' --out "$scratch/run" --quiet)
ppo=(train --config "$src/configs/ppo/cartpole.toml" --set run.total_steps=2 --set ppo.num_envs=1
     --set ppo.rollout_steps=2 --set ppo.minibatches=1 --out "$scratch/run" --quiet)
for name in sac ppo; do
  declare -n cmd=$name
  plain=$(median_ms "$bin" "${cmd[@]}")
  preloaded=$(median_ms env LD_PRELOAD="$torch" "$bin" "${cmd[@]}")
  printf '%-34s %10s %12.1f %16s ms (%.1fx)\n' "train $name, first update" "$plain" \
    "$(echo "$plain - $floor" | bc)" "$preloaded" "$(echo "$preloaded / $plain" | bc -l)"
done
