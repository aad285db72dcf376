#!/bin/bash
# Tetris PPO (configs/ppo/tetris.toml, 16 environments in all) in one process and
# data-parallel over 2 MPI ranks of 8 environments each (the same algorithm), env steps/s
# over the whole run from timing.csv (docs/cluster.md, "How far it scales").
#   scripts/bench_mpi.sh [BINARY] [STEPS]    e.g. scripts/bench_mpi.sh build/gammarl 131072
set -euo pipefail
bin=${1:-build/gammarl} steps=${2:-131072}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI and containers run as root
common="--config configs/ppo/tetris.toml --set run.total_steps=$steps --set discount.kind=fixed --quiet"
rate() { tail -1 "$1/timing.csv" | cut -d, -f4; }
"$bin" train $common --out "$out/one" > /dev/null
"$bin" train $common --set run.env_threads=2 --set run.torch_threads=2 --out "$out/one_2t" > /dev/null
mpirun --oversubscribe --bind-to core -np 2 "$bin" train $common --set ppo.num_envs=8 --out "$out/two" > /dev/null
one=$(rate "$out/one") one2=$(rate "$out/one_2t") two=$(rate "$out/two")
echo "openblas_kernel: $("$bin" --version | awk '/openblas_kernel/ {print $2}')"
printf "%-46s %10s steps/s  %5s\n" "1 process, 1 env thread, 1 torch thread" "$one" "1.00x"
ratio() { awk -v a="$1" -v b="$one" 'BEGIN { printf "%.2fx", a / b }'; }
printf "%-46s %10s steps/s  %5s\n" "1 process, 2 env threads, 2 torch threads" "$one2" "$(ratio "$one2")"
printf "%-46s %10s steps/s  %5s\n" "2 MPI ranks x 8 envs, 1 thread each" "$two" "$(ratio "$two")"
