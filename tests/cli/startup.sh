#!/bin/sh
# --help, --version and `envs` run without LibTorch (issue 39: start-up under 50 ms; the
# launcher loads libgammarl_cli_lite.so for them, cli/route.hpp) and say exactly what the
# whole program says (GAMMARL_CLI_LIBRARY forces it); every other command runs in the whole
# program, which loads LibTorch only when PPO is asked for (train/torch_backend.hpp).
#   startup.sh GAMMARL_BINARY SAC_CONFIG PPO_CONFIG WORK_DIR
set -u
bin=$1 sac=$2 ppo=$3 work=$4
rm -rf "$work" && mkdir -p "$work" || exit 1
. "$(dirname "$0")/common.sh"
whole="$(dirname "$bin")/libgammarl_cli.so"
[ -e "$whole" ] || fail "no $whole beside the executable"
check() {  # check CODE args...: lite and whole program agree, and the lite run loads no LibTorch
  code=$1; shift
  LD_DEBUG=files "$bin" "$@" > "$work/lite.txt" 2> "$work/lite.err"
  got=$?
  [ $got -eq "$code" ] || { cat "$work/lite.txt" "$work/lite.err"; fail "exit $got, expected $code: $*"; }
  ! grep -q "libtorch_cpu" "$work/lite.err" || fail "'gammarl $*' loaded LibTorch"
  grep -q "libgammarl_cli_lite.so" "$work/lite.err" || fail "'gammarl $*' did not use the lite library"
  grep -v "^ *[0-9]*:" "$work/lite.err" > "$work/lite.msg"  # the program's own stderr
  GAMMARL_CLI_LIBRARY="$whole" "$bin" "$@" > "$work/whole.txt" 2> "$work/whole.msg"
  got=$?
  [ $got -eq "$code" ] || fail "the whole program exits $got for: $*"
  cmp -s "$work/lite.txt" "$work/whole.txt" || { diff "$work/lite.txt" "$work/whole.txt"; fail "stdout differs: $*"; }
  cmp -s "$work/lite.msg" "$work/whole.msg" || { diff "$work/lite.msg" "$work/whole.msg"; fail "stderr differs: $*"; }
}
check 0 --version
check 0 --help
check 0 -h
check 0 envs
check 0 envs tetris
check 0 envs --help
check 2 envs no-such-env
check 2          # no command
check 2 --no-such-flag
check 2 --plugin "$work/missing.so" envs
# The other commands run in the whole program.
LD_DEBUG=files "$bin" train --help > /dev/null 2> "$work/train.err" || fail "train --help failed"
grep -q "libgammarl_cli.so" "$work/train.err" || fail "train did not load the whole program"
! grep -q "libtorch_cpu" "$work/train.err" || fail "train --help loaded LibTorch"
LD_DEBUG=files "$bin" no-such-command > /dev/null 2> "$work/unknown.err"
[ $? -eq 2 ] || fail "an unknown command is not a usage error"
grep -q "libgammarl_cli.so" "$work/unknown.err" || fail "an unknown command was not left to the whole program"

# A SAC run trains, evaluates and exports without LibTorch; a PPO run loads it, and only it.
loads() {  # loads FILE: whether the LD_DEBUG=files log FILE shows LibTorch loaded
  grep -q "libtorch_cpu" "$1"
}
sac_set="--set run.total_steps=300 --set sac.learning_starts=100 --set sac.batch_size=16 --set sac.hidden=[16,16] --set sac.adapt_every=100"
LD_DEBUG=files "$bin" train --config "$sac" $sac_set --out "$work/sac" --quiet > /dev/null 2> "$work/sac.err" ||
  { grep -v "^ *[0-9]*:" "$work/sac.err"; fail "the SAC run failed"; }
! loads "$work/sac.err" || fail "a SAC run loaded LibTorch"
[ -s "$work/sac/updates.csv" ] || fail "the SAC run wrote no updates.csv"
LD_DEBUG=files "$bin" eval --run "$work/sac" --episodes 1 > /dev/null 2> "$work/sac_eval.err" || fail "eval of the SAC run failed"
! loads "$work/sac_eval.err" || fail "evaluating a SAC run loaded LibTorch"
LD_DEBUG=files "$bin" export --run "$work/sac" --out "$work/sac.hpp" > /dev/null 2> "$work/sac_export.err" || fail "export of the SAC run failed"
! loads "$work/sac_export.err" || fail "exporting a SAC policy loaded LibTorch"
ppo_set="--set run.total_steps=256 --set ppo.num_envs=2 --set ppo.rollout_steps=64"
LD_DEBUG=files "$bin" train --config "$ppo" $ppo_set --out "$work/ppo" --quiet > /dev/null 2> "$work/ppo.err" ||
  { grep -v "^ *[0-9]*:" "$work/ppo.err"; fail "the PPO run failed"; }
loads "$work/ppo.err" || fail "a PPO run did not load LibTorch"
grep -q "libgammarl_torch.so" "$work/ppo.err" || fail "a PPO run did not load libgammarl_torch.so"
LD_DEBUG=files "$bin" export --run "$work/ppo" --out "$work/ppo.hpp" > /dev/null 2> "$work/ppo_export.err" || fail "export of the PPO run failed"
loads "$work/ppo_export.err" || fail "exporting a PPO policy did not load LibTorch"
# Without its LibTorch part, PPO fails with a message that names the file; SAC does not care.
GAMMARL_TORCH_LIBRARY="$work/missing.so" "$bin" train --config "$ppo" $ppo_set --out "$work/ppo_missing" --quiet > "$work/missing.txt" 2>&1
[ $? -ne 0 ] || fail "a PPO run without libgammarl_torch.so succeeded"
grep -q "LibTorch part, $work/missing.so, which did not load" "$work/missing.txt" || { cat "$work/missing.txt"; fail "no message naming the missing library"; }
GAMMARL_TORCH_LIBRARY="$work/missing.so" "$bin" train --config "$sac" $sac_set --out "$work/sac_missing" --quiet > "$work/missing.txt" 2>&1 ||
  { cat "$work/missing.txt"; fail "a SAC run needed libgammarl_torch.so"; }
echo "ok"
