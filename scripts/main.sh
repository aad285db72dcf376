#!/usr/bin/env bash
# The main job on a fresh machine: install what is needed, build, then train the Tetris
# agent (PPO, parallel agents) with the adaptive discount factor on the default config
# (configs/ppo/tetris.toml: 1M placements, about 2-3 minutes on 2 cores) and print the
# result: lines per episode at the start and the end, where gamma stopped, where the files are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/gammarl train --config configs/ppo/tetris.toml --out "runs/tetris-adaptive-$(date +%Y%m%d-%H%M%S)" "$@"
