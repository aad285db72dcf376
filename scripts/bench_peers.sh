#!/usr/bin/env bash
# gammarl against a peer, whole processes side by side (issue 39): RLtools' own Pendulum SAC
# example (src/rl/environments/pendulum/sac/cpu/training.cpp in BENCHMARK mode, built as its
# CMake benchmark target builds it: -O3 -Ofast -march=native, OpenBLAS) and gammarl's SAC with
# the same settings (64x64 relu networks, batch 100, one environment, one gradient step per
# step, 100 random steps first, a 10k-step replay buffer). Each pair runs A B A B ..., pinned
# to one core with one BLAS thread; medians and their ratio are printed. Also at 30k steps
# (the per-step cost: the difference over 20k steps) and at 256-wide networks with batch 256
# (RLtools' four size constants changed, nothing else); and RLtools' PPO Pendulum example
# (src/rl/environments/pendulum/ppo/cpu, BENCHMARK mode: 4 environments x 1024 steps, 2 epochs
# of minibatches of 256, 64x64 relu, observations normalised, 300k steps) against gammarl's
# PPO set the same way (its initial log-std stays 0 where RLtools' std is 2: the same work).
#   scripts/bench_peers.sh RLTOOLS_CHECKOUT [BUILD_DIR] [PAIRS] [CORE]
# RLtools is never copied into this repository: it is built in a scratch folder.
set -euo pipefail
peer=${1:?usage: scripts/bench_peers.sh RLTOOLS_CHECKOUT [BUILD_DIR] [PAIRS] [CORE]}
build=${2:-build} pairs=${3:-5} core=${4:-0}
gammarl=$(cd "$build" && pwd)/gammarl
src=$(cd "$(dirname "$0")/.." && pwd)
scratch=$(mktemp -d /tmp/gammarl-peers.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
commit=$(git -C "$peer" rev-parse --short HEAD 2>/dev/null || echo unknown)
echo "RLtools $commit; gammarl $(git -C "$src" describe --always --dirty); $(lscpu | sed -n 's/^Model name: *//p'); core $core"
echo "OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-unset} OPENBLAS_L2_SIZE=${OPENBLAS_L2_SIZE:-unset}"

# build_peer NAME STEPS WIDTH BATCH: RLtools' example with its constants set.
build_peer() {
  local name=$1 steps=$2 width=$3 batch=$4 dir=$scratch/$1
  mkdir -p "$dir"
  sed -e "s/STEP_LIMIT = 10000;/STEP_LIMIT = $steps; static constexpr TI REPLAY_BUFFER_CAP = $steps;/" \
      -e "s/_HIDDEN_DIM = 64;/_HIDDEN_DIM = $width;/" -e "s/_BATCH_SIZE = 100;/_BATCH_SIZE = $batch;/" \
      "$peer/src/rl/environments/pendulum/sac/cpu/training.h" > "$dir/training.h"
  cp "$peer/src/rl/environments/pendulum/sac/cpu/training.cpp" "$dir/"
  g++ -std=c++17 -O3 -Ofast -ffast-math -march=native -DRL_TOOLS_BACKEND_ENABLE_OPENBLAS \
      -DRL_TOOLS_BACKEND_ENABLE_BLAS -DRL_TOOLS_DISABLE_HDF5 -DRL_TOOLS_DISABLE_TENSORBOARD \
      -DBENCHMARK -I "$peer/include" "$dir/training.cpp" -o "$dir/run" -lblas -lpthread
}

# The PPO example as its CMake benchmark target builds it.
build_peer_ppo() {
  local dir=$scratch/ppo
  mkdir -p "$dir"
  cp "$peer/src/rl/environments/pendulum/ppo/cpu/"{training.cpp,config.h} "$dir/"
  g++ -std=c++17 -O3 -Ofast -ffast-math -march=native -DRL_TOOLS_BACKEND_ENABLE_OPENBLAS \
      -DRL_TOOLS_BACKEND_ENABLE_BLAS -DRL_TOOLS_DISABLE_HDF5 -DRL_TOOLS_DISABLE_TENSORBOARD \
      -DBENCHMARK -I "$peer/include" "$dir/training.cpp" -o "$dir/run" -lblas -lpthread
}

seconds() {  # seconds CMD...: wall time of one run, pinned, one BLAS thread
  local t0 t1
  t0=$(date +%s%N)
  OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 taskset -c "$core" "$@" > /dev/null 2>&1
  t1=$(date +%s%N)
  echo "scale=3; ($t1 - $t0) / 1000000000" | bc
}
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

# compare LABEL STEPS WIDTH BATCH: prints both medians and gammarl / RLtools.
compare() {
  local label=$1 steps=$2 width=$3 batch=$4 ours=() theirs=()
  build_peer "$label" "$steps" "$width" "$batch"
  for i in $(seq "$pairs"); do
    theirs+=("$(seconds "$scratch/$label/run")")
    rm -rf "$scratch/run-$label"
    ours+=("$(seconds "$gammarl" train --config "$src/configs/sac/pendulum.toml" --quiet \
        --out "$scratch/run-$label" --set "sac.hidden=[$width,$width]" --set sac.batch_size=$batch \
        --set sac.num_envs=1 --set sac.gradient_steps=1 --set sac.learning_starts=100 \
        --set sac.buffer_size=$steps --set run.total_steps=$steps --set run.torch_threads=1 \
        --set run.env_threads=1)")
  done
  local a b
  a=$(median "${ours[@]}") b=$(median "${theirs[@]}")
  printf '%-28s gammarl %7.3f s  RLtools %7.3f s  gammarl/RLtools %.3f  (gammarl: %s; RLtools: %s)\n' \
    "$label" "$a" "$b" "$(echo "$a / $b" | bc -l)" "${ours[*]}" "${theirs[*]}"
  eval "result_${label//-/_}_ours=$a result_${label//-/_}_theirs=$b"
}

# GAMMARL_PEERS_CASES picks the comparisons (default: all): "64" (SAC at 10k and 30k steps, and
# the per-step cost), "256" (SAC) and "ppo".
cases=${GAMMARL_PEERS_CASES:-64 256 ppo}
if [[ " $cases " == *" 64 "* ]]; then
  compare sac-64-10k 10000 64 100
  compare sac-64-30k 30000 64 100
  per_ours=$(echo "($result_sac_64_30k_ours - $result_sac_64_10k_ours) / 20" | bc -l)
  per_theirs=$(echo "($result_sac_64_30k_theirs - $result_sac_64_10k_theirs) / 20" | bc -l)
  printf 'per 1000 steps (30k - 10k): gammarl %.4f s, RLtools %.4f s, gammarl/RLtools %.3f\n' \
    "$per_ours" "$per_theirs" "$(echo "$per_ours / $per_theirs" | bc -l)"
fi
if [[ " $cases " == *" 256 "* ]]; then
  compare sac-256-10k 10000 256 256
fi
if [[ " $cases " == *" ppo "* ]]; then
  build_peer_ppo
  ours=() theirs=()
  for i in $(seq "$pairs"); do
    theirs+=("$(seconds "$scratch/ppo/run")")
    rm -rf "$scratch/run-ppo"
    ours+=("$(seconds "$gammarl" train --config "$src/configs/ppo/pendulum.toml" --quiet \
        --out "$scratch/run-ppo" --set ppo.num_envs=4 --set ppo.rollout_steps=1024 \
        --set ppo.epochs=2 --set ppo.minibatches=16 --set network.activation=relu \
        --set ppo.normalize_rewards=false --set discount.gamma=0.9 --set run.total_steps=303104 \
        --set run.torch_threads=1 --set run.env_threads=1)")
  done
  a=$(median "${ours[@]}") b=$(median "${theirs[@]}")
  printf '%-28s gammarl %7.3f s  RLtools %7.3f s  gammarl/RLtools %.3f  (gammarl: %s; RLtools: %s)\n' \
    ppo-pendulum-300k "$a" "$b" "$(echo "$a / $b" | bc -l)" "${ours[*]}" "${theirs[*]}"
fi
