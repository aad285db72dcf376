#!/usr/bin/env bash
# The main job on a fresh machine: install what is needed, build, then watch the reference
# heuristic player play Tetris in the terminal and print the lines it cleared.
# (Once training lands, this trains the adaptive-discount Tetris agent instead.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
# A 500-piece game at 30 frames per second (about 20 s); the default cap is 10 000 pieces.
build/gammarl play tetris --agent heuristic --render --fps 30 --set max_pieces=500 "$@"
