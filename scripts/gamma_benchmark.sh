#!/usr/bin/env bash
# The gamma benchmark (docs/gamma-benchmark.md), one command per step:
#   scripts/gamma_benchmark.sh run    [--tier cheap|full] [--only a,b] [--scale S] [sweep options...]
#   scripts/gamma_benchmark.sh status [--tier cheap|full] [--only a,b]
#   scripts/gamma_benchmark.sh report [--tier cheap|full]
# `run` runs every variant's sweep in turn (resumable: the same command continues; sweep
# options such as --jobs 2, --seeds 1-5 or --slurm --partition P pass through to each
# `gammarl sweep`); `report` writes the tables and figures to docs/results/gamma-benchmark
# (the landscape, the scores, the aggregates). --scale runs another of the files' scales than
# the tier's own (smoke: a check of the plumbing in seconds). Environment: GAMMARL (the binary; default
# build/gammarl), RUNS (default runs/gamma-benchmark/<tier>), OUT (default
# docs/results/gamma-benchmark/<tier>).
set -euo pipefail
cd "$(dirname "$0")/.."
command=${1:-}
[ -n "$command" ] && shift
tier=cheap only="" scale=""
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --tier) tier=${2:?--tier needs cheap or full}; shift 2 ;;
    --only) only=${2:?--only needs variant names}; shift 2 ;;
    --scale) scale=${2:?--scale needs a scale name}; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
case "$tier" in
  cheap) files=(configs/benchmark/*.toml) ;;
  full) files=(configs/benchmark/full/*.toml) ;;
  *) echo "gamma_benchmark.sh: --tier '$tier' is not cheap or full" >&2; exit 2 ;;
esac
scale=${scale:-$tier}
bin=${GAMMARL:-build/gammarl}
runs=${RUNS:-runs/gamma-benchmark/$tier}
out=${OUT:-docs/results/gamma-benchmark/$tier}
[ -x "$bin" ] || { echo "gamma_benchmark.sh: no binary at $bin (scripts/build.sh, or set GAMMARL)" >&2; exit 2; }
selected=()
for f in "${files[@]}"; do
  name=$(basename "$f" .toml)
  if [ -n "$only" ] && [[ ",$only," != *",$name,"* ]]; then continue; fi
  selected+=("$f")
done
[ ${#selected[@]} -gt 0 ] || { echo "gamma_benchmark.sh: no variant matches --only '$only' in the $tier tier" >&2; exit 2; }

case "$command" in
  run)
    for f in "${selected[@]}"; do
      name=$(basename "$f" .toml)
      echo "== $name ($(date -u +%H:%M:%S))"
      start=$(date +%s)
      "$bin" sweep "$f" --scale "$scale" --out "$runs/$name" "${args[@]}"
      echo "$name,$(( $(date +%s) - start ))" >> "$runs/wall_seconds.csv"
    done ;;
  status)
    for f in "${selected[@]}"; do
      "$bin" sweep "$f" --scale "$scale" --out "$runs/$(basename "$f" .toml)" --status "${args[@]}"
    done ;;
  report)
    "$bin" report "$runs" --out "$out" "${args[@]}"
    # The suite's wall time per variant and call (run time per variant, as the issue asks).
    [ -e "$runs/wall_seconds.csv" ] && { echo "variant,wall_seconds"; cat "$runs/wall_seconds.csv"; } > "$out/wall_seconds.csv"
    echo "report: $out/report.md" ;;
  *) echo "usage: scripts/gamma_benchmark.sh run|status|report [--tier cheap|full] [--only a,b] [options]" >&2; exit 2 ;;
esac
