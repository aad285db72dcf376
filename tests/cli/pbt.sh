#!/bin/sh
# Population-based training of gamma (experiments/pbt.hpp) end to end, on PPO CartPole:
# - the bottom member's checkpoint after an exploit round holds the top member's model.pt and
#   the perturbed gamma of pbt.csv (its next updates.csv rows log it);
# - members trained in this process (--jobs 1) equal members trained as processes (--jobs 2);
# - a population stopped with SIGINT mid-run (exit 130) and run again gives the same pbt.csv
#   and members' files as the uninterrupted one;
# - a sweep with the strategy pbt runs a population per seed and its folder reads as a run.
set -eu
BIN=$1 CONFIG=$(readlink -f "$2") WORK=$3
rm -rf "$WORK"; mkdir -p "$WORK"
fail() { echo "FAIL: $*"; exit 1; }
# Refusals: a controller other than fixed, a bad [pbt] field (exit 2, the field named).
code=0; "$BIN" pbt --config "$CONFIG" --set discount.kind=adaptive --out "$WORK/bad" > "$WORK/bad.txt" 2>&1 || code=$?
[ $code -eq 2 ] && grep -q "fixed gammas" "$WORK/bad.txt" || { cat "$WORK/bad.txt"; fail "discount.kind=adaptive not refused (exit $code)"; }
code=0; "$BIN" pbt --config "$CONFIG" --set pbt.members=1 --out "$WORK/bad" > "$WORK/bad.txt" 2>&1 || code=$?
[ $code -eq 2 ] && grep -q "pbt.members" "$WORK/bad.txt" || { cat "$WORK/bad.txt"; fail "pbt.members=1 not refused (exit $code)"; }
set_args="--set run.total_steps=12288 --set run.env_threads=1 --set pbt.interval=8 --set run.checkpoint_every=100"
# shellcheck disable=SC2086
"$BIN" pbt --config "$CONFIG" $set_args --out "$WORK/whole" --quiet > "$WORK/whole.txt" 2>&1 || { cat "$WORK/whole.txt"; fail "pbt failed"; }
grep -q "best member" "$WORK/whole.txt" || fail "no final line"
[ -f "$WORK/whole/summary.toml" ] && [ -f "$WORK/whole/episodes.csv" ] || fail "the population's folder does not read as a run"
rounds=$(awk -F, 'NR>1 && $7 != -1' "$WORK/whole/pbt.csv" | wc -l)
[ "$rounds" -ge 3 ] || { cat "$WORK/whole/pbt.csv"; fail "expected an exploit in each of 3+ rounds"; }
# Every exploit: the member's next logged gamma is gamma_next (the first row after the round).
awk -F, 'NR>1 && $7 != -1 {print $2, $3, $8}' "$WORK/whole/pbt.csv" | while read -r update member next; do
  got=$(awk -F, -v u="$update" 'NR==1 {for (i = 1; i <= NF; i++) if ($i == "gamma") c = i; next} $1 == u + 1 {print $c}' "$WORK/whole/members/member$member/updates.csv")
  awk -v a="$got" -v b="$next" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1e-12) }' || fail "member $member after update $update logs gamma $got, pbt.csv says $next"
done
# The copy: run one round alone, then compare the exploited member's model with its source.
# shellcheck disable=SC2086
"$BIN" pbt --config "$CONFIG" --set run.total_steps=4096 --set run.env_threads=1 --set pbt.interval=8 --out "$WORK/copy" --quiet > /dev/null 2>&1 || fail "short pbt failed"
line=$(awk -F, 'NR>1 && $1 == 0 && $7 != -1' "$WORK/copy/pbt.csv" | head -1)
[ -n "$line" ] || fail "no exploit in round 0"
member=$(echo "$line" | cut -d, -f3) source=$(echo "$line" | cut -d, -f7)
# The checkpoint at update 8 of the member (rewritten by the exploit) holds the source's model.
cmp "$WORK/copy/members/member$member/checkpoints/update-000008/model.pt" "$WORK/copy/members/member$source/checkpoints/update-000008/model.pt" ||
  fail "member $member's checkpoint does not hold member $source's model"
# ... and the rest of its own: its environments, counters and streams (state.bin) stay its own.
cmp -s "$WORK/copy/members/member$member/checkpoints/update-000008/state.bin" "$WORK/copy/members/member$source/checkpoints/update-000008/state.bin" &&
  fail "member $member's state.bin is its source's"
# A burn-in: round -1 at update 4 (no exploit), the first exploit at 4 + 8 = 12.
# shellcheck disable=SC2086
"$BIN" pbt --config "$CONFIG" --set run.total_steps=4096 --set run.env_threads=1 --set pbt.interval=8 --set pbt.warmup=4 --out "$WORK/warm" --quiet > /dev/null 2>&1 || fail "pbt with a warm-up failed"
[ "$(awk -F, '$1 == -1 && $2 == 4 && $7 == -1' "$WORK/warm/pbt.csv" | wc -l)" -eq 4 ] || { cat "$WORK/warm/pbt.csv"; fail "no round -1 at update 4"; }
[ "$(awk -F, '$1 == 0 && $2 == 12 && $7 != -1' "$WORK/warm/pbt.csv" | wc -l)" -eq 1 ] || { cat "$WORK/warm/pbt.csv"; fail "round 0's exploit is not at update 12"; }
# Processes: the same population.
# shellcheck disable=SC2086
"$BIN" pbt --config "$CONFIG" $set_args --out "$WORK/procs" --jobs 2 --quiet > /dev/null 2>&1 || fail "pbt --jobs 2 failed"
cmp "$WORK/whole/pbt.csv" "$WORK/procs/pbt.csv" || fail "--jobs 2 gives another pbt.csv"
for m in 0 1 2 3; do
  cmp "$WORK/whole/members/member$m/episodes.csv" "$WORK/procs/members/member$m/episodes.csv" || fail "member $m differs with --jobs 2"
done
# Interrupted and continued.
# shellcheck disable=SC2086
"$BIN" pbt --config "$CONFIG" $set_args --out "$WORK/parts" --quiet > "$WORK/parts.txt" 2>&1 &
pid=$!
i=0
lines() { if [ -f "$1" ]; then wc -l < "$1"; else echo 0; fi; }
while [ "$(lines "$WORK/parts/pbt.csv")" -lt 9 ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i + 1)); done
kill -INT $pid
code=0; wait $pid || code=$?
[ -f "$WORK/parts/summary.toml" ] && echo "note: the population finished before the stop"
[ $code -eq 130 ] || [ -f "$WORK/parts/summary.toml" ] || { cat "$WORK/parts.txt"; fail "stopped population exited $code, not 130"; }
# shellcheck disable=SC2086
"$BIN" pbt --config "$CONFIG" $set_args --out "$WORK/parts" --quiet > /dev/null 2>&1 || fail "continuing failed"
cmp "$WORK/whole/pbt.csv" "$WORK/parts/pbt.csv" || fail "the continued population's pbt.csv differs"
for m in 0 1 2 3; do
  for f in episodes.csv updates.csv; do
    cmp "$WORK/whole/members/member$m/$f" "$WORK/parts/members/member$m/$f" || fail "member $m's $f differs after the stop"
  done
done
cmp "$WORK/whole/episodes.csv" "$WORK/parts/episodes.csv" || fail "the best member differs"
# A sweep with the strategy pbt.
cat > "$WORK/sweep.toml" <<TOML
[sweep]
name = "pbt-check"
config = "$CONFIG"
strategies = ["fixed-0.9", "pbt"]
seeds = [1]
metric = "return"
set = ["run.env_threads=1", "pbt.interval=8"]
[scale.tiny]
set = ["run.total_steps=6144"]
TOML
"$BIN" sweep "$WORK/sweep.toml" --scale tiny --jobs 2 --out "$WORK/sweep" > "$WORK/sweep.txt" 2>&1 || { cat "$WORK/sweep.txt"; fail "sweep failed"; }
[ -f "$WORK/sweep/pbt/seed1/summary.toml" ] && [ -f "$WORK/sweep/pbt/seed1/pbt.csv" ] || fail "the sweep ran no population"
[ -d "$WORK/sweep/pbt/seed1/members/member3" ] || fail "the population has not 4 members"
"$BIN" report "$WORK/sweep" --out "$WORK/report" > /dev/null 2>&1 || fail "report failed"
grep -q "pbt" "$WORK/report/"*/summary.csv 2>/dev/null || grep -rq "pbt" "$WORK/report" || fail "the report does not show pbt"
echo "pbt: ok"
