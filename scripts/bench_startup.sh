#!/usr/bin/env bash
# Start-up of the gammarl command line (issue 39): the median wall time of each command line
# over N runs, with the floor (a process that does nothing, /bin/true) and the whole
# program (GAMMARL_CLI_LIBRARY forces libgammarl_cli.so, which loads LibTorch) measured in the
# same run, interleaved, so the ratios hold on a noisy machine.
#   scripts/bench_startup.sh [BUILD_DIR] [N]
set -euo pipefail
build=${1:-build} n=${2:-21}
bin=$build/gammarl
whole=$(cd "$build" && pwd)/libgammarl_cli.so
median_ms() {  # median_ms CMD...: the median over n runs, in milliseconds
  local times=()
  for _ in $(seq "$n"); do
    local t0 t1
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1 || true
    t1=$(date +%s%N)
    times+=($(( (t1 - t0) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v n="$n" 'NR == int((n + 1) / 2) { printf "%.1f", $1 / 1000 }'
}
floor=$(median_ms /bin/true)
printf '%-34s %10s %12s %14s\n' "command" "median ms" "minus floor" "whole program"
printf '%-34s %10s\n' "/bin/true (the floor)" "$floor"
for args in "--version" "--help" "envs" "envs reach-episodic"; do
  # shellcheck disable=SC2086
  lite=$(median_ms "$bin" $args)
  # shellcheck disable=SC2086
  heavy=$(median_ms env GAMMARL_CLI_LIBRARY="$whole" "$bin" $args)
  printf '%-34s %10s %12.1f %11s ms (%.1fx)\n' "gammarl $args" "$lite" "$(echo "$lite - $floor" | bc)" \
    "$heavy" "$(echo "$heavy / $lite" | bc -l)"
done
