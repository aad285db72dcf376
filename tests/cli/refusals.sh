#!/bin/sh
# Every bad value is refused before anything is made (issue 33, items 1, 4 and 5): exit 2, one
# line naming the key and where it came from (the file, or the --set), no run folder left
# behind; a thread count far beyond the machine is refused at once, before any pool exists;
# `eval` on a run whose config.toml was emptied or edited names the file and what changed;
# `sweep --dry-run` checks the whole plan.
#   refusals.sh GAMMARL_BINARY CARTPOLE_CONFIG TETRIS_SWEEP WORK_DIR
set -u
bin=$1 config=$2 sweep=$3 work=$4
rm -rf "$work" && mkdir -p "$work" || exit 1
. "$(dirname "$0")/common.sh"
one_line() { [ "$(wc -l < "$work/out.txt")" -eq 1 ] || { cat "$work/out.txt"; fail "not one line: $*"; }; }
says() { grep -qF -- "$1" "$work/out.txt" || { cat "$work/out.txt"; fail "no '$1'"; }; }

# Item 5: refused by --print-config and by train, naming the --set; no folder is made.
for set in discount.kind=adaptve discount.gamma=1.5 ppo.num_envs=-1 env.width=12 \
           run.torch_threads=100000 run.env_threads=1000; do
  expect 2 "$bin" train --config "$config" --set "$set" --print-config
  one_line "$set"; says "--set '$set'"
  expect 2 timeout 20 "$bin" train --config "$config" --set "$set" --out "$work/run" --quiet
  says "--set '$set'"
  [ ! -e "$work/run" ] || fail "train --set $set left '$work/run' behind"
done
# The key names the field; an option the environment does not take lists those it takes.
expect 2 "$bin" train --config "$config" --set ppo.num_envs=-1 --print-config
says "ppo.num_envs = -1 is invalid"
expect 2 "$bin" train --config "$config" --set env.width=12 --print-config
says "CartPole-v1: unknown option 'width'; known options: action_noise, force_noise, max_steps, tau"
# A value from the file is blamed on the file.
sed 's/^num_envs *=.*/num_envs = -3/' "$config" > "$work/bad.toml"
grep -q "num_envs = -3" "$work/bad.toml" || fail "could not write a bad config"
expect 2 "$bin" train --config "$work/bad.toml" --print-config
one_line bad.toml; says "$work/bad.toml: ppo.num_envs = -3 is invalid"

# Item 4: eval on a run whose config.toml was emptied, or edited.
expect 0 "$bin" train --config "$config" --set run.total_steps=1024 --out "$work/trained" --quiet
cp "$work/trained/config.toml" "$work/config.toml.orig"
: > "$work/trained/config.toml"
expect 2 "$bin" eval --run "$work/trained" --episodes 1
one_line "eval empty"; says "$work/trained/config.toml' is empty"
sed 's/^hidden *=.*/hidden = [8, 8]/' "$work/config.toml.orig" > "$work/trained/config.toml"
expect 2 "$bin" eval --run "$work/trained" --episodes 1
one_line "eval edited"; says "network.hidden: [64, 64] -> [8, 8]"
cp "$work/config.toml.orig" "$work/trained/config.toml"
expect 0 "$bin" eval --run "$work/trained" --episodes 1

# Item 5, sweeps: the plan is checked in full by --dry-run.
dir=$(dirname "$sweep")
sed "s#^config = \"\\(.*\\)\"#config = \"$dir/\\1\"#" "$sweep" > "$work/base.toml"
expect 0 "$bin" sweep "$work/base.toml" --dry-run --out "$work/sw"
sed 's#^config = .*#config = "/nonexistent.toml"#' "$work/base.toml" > "$work/s.toml"
expect 2 "$bin" sweep "$work/s.toml" --dry-run --out "$work/sw"; says "config = '/nonexistent.toml'"
sed 's#^metric = .*#metric = "nope"#' "$work/base.toml" > "$work/s.toml"
expect 2 "$bin" sweep "$work/s.toml" --dry-run --out "$work/sw"; says "metric = 'nope' is invalid"
sed 's#^set = \["run.total_steps=[0-9]*"#set = ["run.total_steps=nan"#' "$work/base.toml" > "$work/s.toml"
grep -q "total_steps=nan" "$work/s.toml" || fail "could not write the nan sweep"
expect 2 "$bin" sweep "$work/s.toml" --dry-run --out "$work/sw"; says "set 'run.total_steps=nan'"
sed 's#^name = .*#name = "../../x"#' "$work/base.toml" > "$work/s.toml"
expect 2 "$bin" sweep "$work/s.toml" --dry-run --out "$work/sw"; says "name = '../../x' is invalid"
[ ! -e "$work/sw" ] || fail "a refused sweep made its folder"
echo "ok"
