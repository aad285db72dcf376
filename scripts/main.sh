#!/usr/bin/env bash
# The main job on a fresh machine: install what is needed, build, then train the Tetris
# agent (PPO, parallel agents) with the adaptive discount factor on the default config
# (configs/ppo/tetris.toml: 1M placements) and print the result: lines per episode at the
# start and the end, where gamma stopped, where the files are. The schedule is named (the
# library's default is a fixed 0.99).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/gammarl train --config configs/ppo/tetris.toml --set discount.kind=adaptive --out "runs/tetris-adaptive-$(date +%Y%m%d-%H%M%S)" "$@"
