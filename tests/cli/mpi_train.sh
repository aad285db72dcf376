#!/bin/sh
# Data-parallel PPO over MPI for real (docs/cluster.md): `mpirun -np 2` started by the test.
#   - 2 ranks x E environments equal 1 process x 2E environments: episodes.csv byte for byte,
#     updates.csv within 1e-5 (only the order of floating-point sums differs; CartPole with the
#     adaptive discount and its probe critics, and the Tetris CNN);
#   - the ranks hold identical parameters, optimiser states and random streams after every
#     update (GAMMARL_CHECK_RANKS_EVERY=1 makes the trainer compare their checksums, and stop
#     with an error if they differ);
#   - a 2-rank run interrupted and resumed with mpirun equals the uninterrupted one byte for
#     byte; resuming it in one process, or SAC over 2 ranks, is refused with exit 2.
#   mpi_train.sh GAMMARL_BINARY TINY_CARTPOLE_CONFIG TETRIS_CONFIG PENDULUM_CONFIG WORK_DIR
set -u
bin=$1 cartpole=$2 tetris=$3 pendulum=$4 work=$5
command -v mpirun > /dev/null || { echo "SKIP: no mpirun (apt-get install openmpi-bin)"; exit 77; }
"$bin" --version | grep -q "mpi *Open MPI" ||
  { echo "SKIP: this gammarl was built without MPI"; exit 77; }
rm -rf "$work" && mkdir -p "$work" || exit 1
# Root (CI): Open MPI refuses to run as root without these.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi="mpirun --oversubscribe -np 2"
. "$(dirname "$0")/common.sh"
# Every column of two updates.csv files: integers equal, the rest within 1e-5 (relative to
# the larger of 1 and the values).
close() {
  /usr/bin/python3 - "$1" "$2" <<'EOF' || fail "$1 and $2 differ beyond 1e-5"
import csv, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
assert a[0] == b[0] and len(a) == len(b), "different columns or rows"
worst = 0.0
for ra, rb in zip(a[1:], b[1:]):
    for name, x, y in zip(a[0], ra, rb):
        if x == y: continue
        assert x and y and name not in ("update", "env_steps", "episodes"), (name, x, y)
        worst = max(worst, abs(float(x) - float(y)) / max(1.0, abs(float(x)), abs(float(y))))
assert worst <= 1e-5, worst
print(f"{sys.argv[1]}: {len(a) - 1} rows, largest difference {worst:.2e}")
EOF
}
# 2 ranks x 2 envs into $work/NAME_two, 1 process x 4 envs into $work/NAME_one: the same
# episodes, updates within 1e-5.   same_as_one_process NAME CONFIG --set ...
# With continuous actions (EPISODES=close) the episodes are the same within 1e-5 too: a
# Gaussian action moves with its mean's last bits, which differ with the batch the network
# evaluates (2 rows or 4), where a sampled discrete action does not.
same_as_one_process() {
  name=$1 config=$2; shift 2
  expect 0 $mpi "$bin" train --config "$config" --set ppo.num_envs=2 "$@" --out "$work/${name}_two"
  expect 0 "$bin" train --config "$config" --set ppo.num_envs=4 "$@" --out "$work/${name}_one"
  if [ "${EPISODES:-equal}" = close ]; then
    close "$work/${name}_two/episodes.csv" "$work/${name}_one/episodes.csv"
  else
    cmp -s "$work/${name}_two/episodes.csv" "$work/${name}_one/episodes.csv" ||
      fail "$name: 2 ranks x 2 envs and 1 process x 4 envs have different episodes"
  fi
  close "$work/${name}_two/updates.csv" "$work/${name}_one/updates.csv"
}
export GAMMARL_CHECK_RANKS_EVERY=1
tiny="--set run.total_steps=1280 --quiet"

# CartPole, adaptive discount with probe critics (the tiny config's default schedule).
same_as_one_process cartpole "$cartpole" $tiny
grep -q "^ranks = 2" "$work/cartpole_two/summary.toml" || fail "summary.toml does not record 2 ranks"
test ! -e "$work/cartpole_two/rank1" || fail "rank 1 wrote files of its own"

# Interrupted after 3 updates, resumed over 2 ranks: the uninterrupted run, byte for byte.
expect 130 $mpi "$bin" train --config "$cartpole" --set ppo.num_envs=2 $tiny --out "$work/resumed" \
  --stop-after-updates 3
expect 0 $mpi "$bin" train --resume "$work/resumed" --quiet
for f in episodes.csv updates.csv; do
  cmp -s "$work/resumed/$f" "$work/cartpole_two/$f" || fail "the resumed 2-rank run's $f differs"
done
expect 2 "$bin" train --resume "$work/cartpole_two"
grep -q "mpirun -np 2" "$work/out.txt" || fail "resuming a 2-rank run in one process is not refused by name"

# The Tetris CNN (convolutions, the shared-network fast path), fixed discount.
ttiny="--set ppo.rollout_steps=16 --set ppo.epochs=2 --set run.total_steps=256 --set discount.kind=fixed --quiet"
same_as_one_process tetris "$tetris" $ttiny

# PPO on continuous actions (issue 38: the Gaussian policy; each rank skips the others'
# normals in the run's one stream), on Pendulum, adaptive discount, observations and rewards
# normalised with statistics over every rank's environments.
EPISODES=close same_as_one_process ppo_pendulum "$cartpole" $tiny --set run.env=Pendulum-v1 \
  --set ppo.normalize_observations=true --set ppo.normalize_rewards=true

# SAC is not data-parallel: refused by name, every rank ended.
expect 2 $mpi "$bin" train --config "$pendulum" $tiny --out "$work/sac"
grep -q "trains in one process" "$work/out.txt" || fail "SAC over 2 ranks is not refused by name"
# The meta-gradient discount is not data-parallel either.
expect 2 $mpi "$bin" train --config "$cartpole" $tiny --set discount.kind=meta --out "$work/meta"
grep -q "discount.kind = 'meta' trains in one process" "$work/out.txt" || fail "meta over 2 ranks is not refused by name"
echo "ok"
