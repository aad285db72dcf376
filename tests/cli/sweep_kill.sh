#!/bin/sh
# `kill -9` of a sweep: its trainings stop with it (SIGTERM from the kernel: each writes a
# checkpoint and exits) and hold no lock, so the same command runs again at once and
# finishes every run, resumed exactly where it stopped.
#   sweep_kill.sh GAMMARL_BINARY WORK_DIR
set -u
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work" || exit 1
cp "$(dirname "$0")/../fixtures/tiny_ppo_cartpole.toml" "$work/tiny.toml" || exit 1
cat > "$work/sweep.toml" <<'TOML'
[sweep]
name = "kill"
config = "tiny.toml"
strategies = ["fixed-0.9"]
seeds = [1, 2]
metric = "return"
set = ["run.env_threads=1"]
[scale.quick]
set = ["run.total_steps=60000"]
TOML
fail() { echo "FAIL: $*"; exit 1; }
"$bin" sweep "$work/sweep.toml" --jobs 2 --out "$work/out" > "$work/first.txt" 2>&1 &
sweep=$!
i=0  # wait until both trainings have written a checkpoint
while [ "$(find "$work/out" -name latest -path "*checkpoints*" 2>/dev/null | wc -l)" -lt 2 ]; do
  i=$((i + 1)); [ $i -lt 600 ] || fail "no checkpoints after 60 s"; sleep 0.1
done
kill -9 $sweep
wait $sweep 2>/dev/null
i=0  # the trainings go with it
while pgrep -f "train .*$work/out" > /dev/null; do
  i=$((i + 1)); [ $i -lt 300 ] || fail "trainings still running 30 s after kill -9 of the sweep"
  sleep 0.1
done
"$bin" sweep "$work/sweep.toml" --jobs 2 --out "$work/out" > "$work/second.txt" 2>&1 \
  || { cat "$work/second.txt"; fail "the second sweep failed"; }
[ "$(find "$work/out" -name summary.toml | wc -l)" -eq 2 ] || fail "not every run finished"
# Where it stands, as a table, as JSON, and as the plan of a re-run (which would run nothing).
"$bin" sweep "$work/sweep.toml" --out "$work/out" --status > "$work/status.txt" 2>&1 || fail "--status"
grep -Eq "^all +2 +0 +0 +0 +0 +0$" "$work/status.txt" || fail "--status: $(cat "$work/status.txt")"
"$bin" sweep "$work/sweep.toml" --out "$work/out" --status --json > "$work/status.json" 2>&1 || fail "--json"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['totals']['done'] == 2 and d['totals']['total'] == 2, d" \
  "$work/status.json" || fail "--status --json: $(cat "$work/status.json")"
"$bin" sweep "$work/sweep.toml" --out "$work/out" --dry-run > "$work/plan.txt" 2>&1 || fail "--dry-run"
[ "$(grep -c "done (skipped)" "$work/plan.txt")" -eq 2 ] || fail "--dry-run: $(cat "$work/plan.txt")"
"$bin" sweep "$work/sweep.toml" --out "$work/out" --json > /dev/null 2>&1
[ $? -eq 2 ] || fail "--json without --status was not a usage error"
echo "ok"
