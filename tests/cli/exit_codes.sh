#!/bin/sh
# The exit codes of docs/cli.md, and --version: 0 done, 1 runtime failure, 2 usage error,
# 130 interrupted (3, diverged: Cli.DivergedRunExitsWith3). A finished run's summary.toml
# records the build --version prints.
#   exit_codes.sh GAMMARL_BINARY CARTPOLE_CONFIG WORK_DIR
set -u
bin=$1 config=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect CODE what... -- command...
  code=$1; shift
  "$@" > "$work/out.txt" 2>&1
  got=$?
  [ $got -eq "$code" ] || { cat "$work/out.txt"; fail "exit $got, expected $code: $*"; }
}

expect 0 "$bin" --version
grep -Eq '^gammarl [0-9]+\.[0-9]+\.[0-9]+ \(git [^)]+\)$' "$work/out.txt" || fail "no version line"
for item in libtorch mujoco openblas openblas_kernel compiler build_type; do
  grep -Eq "^  $item +[^ ]" "$work/out.txt" || fail "--version does not name $item"
done
git=$(sed -n 's/^gammarl .* (git \(.*\))$/\1/p' "$work/out.txt")
expect 0 "$bin" --help
grep -q "Exit codes: 0 done, 1 runtime failure" "$work/out.txt" || fail "--help has no exit codes"

expect 2 "$bin" train --config "$work/no-such-config.toml"
expect 2 "$bin" train --config "$config" --set ppo.no_such_field=1 --print-config
expect 2 "$bin" sweep "$work/no-such-sweep.toml"
expect 2 "$bin" envs no-such-env
# envs NAME lists every option with its type, default, allowed values and doc line.
expect 0 "$bin" envs reach-episodic
grep -q "^  noise_std (number, default 0.01)$" "$work/out.txt" || fail "envs NAME: $(cat "$work/out.txt")"
grep -q "^      sigma of the Gaussian joint noise per step, rad; a number in \[0, 1\]$" "$work/out.txt" ||
  fail "envs NAME has no doc line for noise_std"
expect 1 "$bin" train --config "$config" --set run.total_steps=512 --out /proc/gammarl-exit-codes --quiet

# Interrupted: 130, resumable; resumed to the end: 0, and summary.toml names the build.
"$bin" train --config "$config" --set run.total_steps=100000 --set run.checkpoint_every=2 \
  --out "$work/run" --quiet > "$work/train.txt" 2>&1 &
pid=$!
i=0
until [ -e "$work/run/checkpoints/latest" ]; do
  i=$((i + 1)); [ $i -lt 600 ] || fail "no checkpoint in 60 s"; sleep 0.1
done
kill -INT $pid
wait $pid
got=$?
[ $got -eq 130 ] || { cat "$work/train.txt"; fail "an interrupted training exited $got, not 130"; }
[ -e "$work/run/summary.toml" ] && fail "an interrupted run has a summary.toml"
expect 0 "$bin" train --resume "$work/run" --quiet
grep -q '^\[build\]$' "$work/run/summary.toml" || fail "summary.toml has no [build] table"
grep -qF "git = \"$git\"" "$work/run/summary.toml" || fail "summary.toml's git is not '$git'"

# eval --json: one JSON object whose mean is the mean of its episodes, and the text's mean.
expect 0 "$bin" eval --run "$work/run" --episodes 3 --json
python3 - "$work/out.txt" << 'PY' || fail "eval --json: $(cat "$work/out.txt")"
import json, sys
d = json.load(open(sys.argv[1]))
returns = [e["return"] for e in d["per_episode"]]
assert len(returns) == 3 and d["episodes"] == 3, d
assert abs(d["mean"]["return"] - sum(returns) / 3) < 1e-9, d
print(f'{d["mean"]["return"]:.2f}', file=open(sys.argv[1] + ".mean", "w"))
PY
expect 0 "$bin" eval --run "$work/run" --episodes 3
grep -q "^mean over 3 episodes: return $(cat "$work/out.txt.mean")" "$work/out.txt" ||
  fail "eval's text mean differs from its JSON mean"
echo "ok"
