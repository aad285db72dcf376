#!/bin/sh
# A Ctrl-C or SIGTERM while gammarl starts (LibTorch takes about half a second to load) is a
# stop like any other (issue 33, item 7): `train` checkpoints and exits 130, and the run
# resumes; other commands exit 130 with "gammarl: interrupted". Before the launcher
# (cli/launcher.cpp) such a signal killed the process raw (exit -15).
#   early_signals.sh GAMMARL_BINARY CARTPOLE_CONFIG WORK_DIR
set -u
bin=$1 config=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
. "$(dirname "$0")/common.sh"
for delay in 0.01 0.05 0.15 0.3; do
  for signal in TERM INT; do
    run=$work/run-$signal-$delay
    # (Started with &, it inherits SIGINT ignored; gammarl installs its handler regardless,
    # as its training loop always did.)
    "$bin" train --config "$config" --set run.total_steps=2048 --out "$run" --quiet \
      > "$work/out.txt" 2>&1 &
    pid=$!
    sleep $delay
    kill -$signal $pid
    wait $pid
    code=$?
    [ $code -eq 130 ] || { cat "$work/out.txt"; fail "SIG$signal after ${delay}s: exit $code, expected 130"; }
    grep -q "continue with: gammarl train --resume" "$work/out.txt" || { cat "$work/out.txt"; fail "no resume hint"; }
    expect 0 "$bin" train --resume "$run" --quiet
    test -e "$run/summary.toml" || fail "the run stopped at SIG$signal after ${delay}s did not finish"
  done
  # A command without training, in the whole program (LibTorch loads first): 130.
  "$bin" play CartPole-v1 --agent random --episodes 3 > "$work/out.txt" 2>&1 &
  pid=$!
  sleep $delay
  kill -TERM $pid
  wait $pid
  code=$?
  # (play ends by itself after its libraries load: a signal before that must give 130)
  [ $code -eq 130 ] || [ $code -eq 0 ] || { cat "$work/out.txt"; fail "play: exit $code after SIGTERM at ${delay}s"; }
  [ $code -eq 130 ] && interrupted_play=yes
  # envs starts in milliseconds (no LibTorch): it ends by itself or with 130, nothing else.
  "$bin" envs > "$work/out.txt" 2>&1 &
  pid=$!
  sleep $delay
  kill -TERM $pid 2>/dev/null
  wait $pid
  code=$?
  [ $code -eq 130 ] || [ $code -eq 0 ] || { cat "$work/out.txt"; fail "envs: exit $code after SIGTERM at ${delay}s"; }
done
[ "${interrupted_play:-}" = yes ] || fail "play was never interrupted while it started"
echo "ok"
