#!/bin/sh
# The gamma benchmark (docs/gamma-benchmark.md): every variant's plan validates at its cheap
# budget; the suite script runs two variants at the smoke scale and `report` writes the
# landscape, the scores and the figures; bad tiers and names are refused.
# Usage: gamma_benchmark.sh GAMMARL SOURCE_DIR WORK_DIR
bin=$1 source=$2 work=$3
. "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work"
cd "$source" || fail "no source folder $source"

count=0
for f in configs/benchmark/*.toml; do
  expect 0 "$bin" sweep "$f" --scale cheap --dry-run --out "$work/dry/$(basename "$f" .toml)"
  grep -q "^170 runs: 0 done, 170 to run" "$work/out.txt" || { cat "$work/out.txt"; fail "$f: not 17 strategies x 10 seeds"; }
  count=$((count + 1))
done
[ $count -ge 10 ] || fail "only $count variants in configs/benchmark (at least 10)"
for f in configs/benchmark/full/*.toml; do
  expect 0 "$bin" sweep "$f" --scale full --dry-run --out "$work/dry-full/$(basename "$f" .toml)"
  grep -q "^170 runs: 0 done, 170 to run" "$work/out.txt" || { cat "$work/out.txt"; fail "$f: not 17 strategies x 10 seeds"; }
done

export GAMMARL="$bin" RUNS="$work/runs" OUT="$work/out"
expect 2 scripts/gamma_benchmark.sh run --tier bogus
grep -q "not cheap or full" "$work/out.txt" || fail "a bad tier was not named"
expect 2 scripts/gamma_benchmark.sh run --only no-such-variant
grep -q "no variant matches --only 'no-such-variant'" "$work/out.txt" || fail "a bad variant was not named"

expect 0 scripts/gamma_benchmark.sh run --only chain-short,cartpole-coarse-step --scale smoke --seeds 1-3 --jobs 2
[ "$(find "$RUNS" -name summary.toml -not -path "*/members/*" | wc -l)" -eq 102 ] || fail "expected 2 x 17 x 3 finished runs"
expect 0 scripts/gamma_benchmark.sh report
for f in landscape.csv variants.csv scores.csv rank.csv finals.csv aggregate.csv landscape.png aggregate.png report.md; do
  [ -s "$OUT/$f" ] || fail "report wrote no $f"
done
grep -q "^## The gamma benchmark (2 variants" "$OUT/report.md" || fail "report.md has no benchmark section"
[ "$(grep -c -e '^chain-short,' -e '^cartpole-coarse-step,' "$OUT/variants.csv")" -eq 2 ] || fail "variants.csv lacks a variant"
# Every strategy of both variants is scored, with the gamma it ended at.
[ "$(grep -c '^chain-short,' "$OUT/scores.csv")" -eq 17 ] || fail "scores.csv lacks chain-short's strategies"
grep -q '^chain-short,adaptive,3,' "$OUT/scores.csv" || fail "no adaptive score on chain-short"
grep -q '^chain-short,bandit,3,' "$OUT/scores.csv" || fail "no bandit score on chain-short"
echo "gamma benchmark: ok"
