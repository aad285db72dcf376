#!/bin/sh
# `train --resume DIR --set run.total_steps=N` through the command line (docs/cli.md,
# "Extending a run"): refused while the learning rate anneals unless --extend-anneal, refused
# for a shorter length or another field; an accepted extension finishes the longer run, and a
# SAC run extended equals the longer run byte for byte.
#   extend_run.sh GAMMARL_BINARY CARTPOLE_CONFIG PENDULUM_CONFIG WORK_DIR
set -u
bin=$1 ppo=$2 sac=$3 work=$4
rm -rf "$work" && mkdir -p "$work" || exit 1
. "$(dirname "$0")/common.sh"

expect 0 "$bin" train --config "$ppo" --set run.total_steps=2048 --out "$work/ppo" --quiet
test -f "$work/ppo/summary.toml" || fail "the first run did not finish"
expect 2 "$bin" train --resume "$work/ppo" --set run.total_steps=4096
grep -q -- "--extend-anneal" "$work/out.txt" || fail "the annealing refusal does not name --extend-anneal"
expect 2 "$bin" train --resume "$work/ppo" --set run.total_steps=1024 --extend-anneal
grep -q "does not extend" "$work/out.txt" || fail "a shorter length is not refused by name"
expect 2 "$bin" train --resume "$work/ppo" --set ppo.clip=0.1
grep -q "run.total_steps=N" "$work/out.txt" || fail "another field is not refused by name"
expect 2 "$bin" train --resume "$work/ppo" --extend-anneal
test -f "$work/ppo/summary.toml" || fail "a refused extension removed summary.toml"
expect 0 "$bin" train --resume "$work/ppo" --set run.total_steps=4096 --extend-anneal --quiet
grep -q "^env_steps = 4096" "$work/ppo/summary.toml" || fail "the extended run did not reach 4096 steps"
grep -q "^total_steps = 4096 " "$work/ppo/config.toml" || fail "config.toml does not say 4096"

# SAC has no annealing: extended, it is the longer run.
set_sac="--set run.env_threads=1 --set sac.learning_starts=200 --set sac.batch_size=32 --set sac.buffer_size=2000 --set sac.hidden=[32,32] --set sac.adapt_every=200"
expect 0 "$bin" train --config "$sac" $set_sac --set run.total_steps=1200 --out "$work/sac_long" --quiet
expect 0 "$bin" train --config "$sac" $set_sac --set run.total_steps=600 --out "$work/sac" --quiet
expect 0 "$bin" train --resume "$work/sac" --set run.total_steps=1200 --quiet
for f in episodes.csv updates.csv config.toml; do
  cmp -s "$work/sac/$f" "$work/sac_long/$f" || fail "extended SAC run's $f differs from the longer run's"
done
echo "ok"
