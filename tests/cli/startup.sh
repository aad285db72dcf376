#!/bin/sh
# --help, --version and `envs` run without LibTorch (issue 39: start-up under 50 ms; the
# launcher loads libgammarl_cli_lite.so for them, cli/route.hpp) and say exactly what the
# whole program says (GAMMARL_CLI_LIBRARY forces it); every other command still loads it.
#   startup.sh GAMMARL_BINARY WORK_DIR
set -u
bin=$1 work=$2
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
grep -q "libtorch_cpu" "$work/train.err" || fail "train did not load the whole program"
LD_DEBUG=files "$bin" no-such-command > /dev/null 2> "$work/unknown.err"
[ $? -eq 2 ] || fail "an unknown command is not a usage error"
grep -q "libgammarl_cli.so" "$work/unknown.err" || fail "an unknown command was not left to the whole program"
echo "ok"
