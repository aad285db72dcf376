#!/bin/sh
# Under an address-space limit (ulimit -v: a memory-limited Slurm job), a training either runs
# or fails with one line and exit 1 or 2 (issue 33, item 1): never a hang (OpenBLAS retries
# a buffer it cannot have for ever; LibTorch's pool waits for workers that never started)
# and never an abort (std::bad_alloc in LibTorch's start-up). From "cannot load" through
# "cannot reserve OpenBLAS's buffer" to a finished run, at limits from 300 MB to 1.2 GB.
#   memory_limit.sh GAMMARL_BINARY CARTPOLE_CONFIG WORK_DIR
set -u
bin=$1 config=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
. "$(dirname "$0")/common.sh"
finished=no
for kib in 300000 500000 600000 700000 800000 850000 900000 1000000 1200000; do
  rm -rf "$work/run"
  (ulimit -v $kib && exec timeout -k 5 60 "$bin" train --config "$config" --set run.total_steps=2048 \
     --out "$work/run" --quiet) > "$work/out.txt" 2> "$work/err.txt"
  code=$?
  case $code in
    0) finished=yes ;;
    1|2) [ "$(wc -l < "$work/err.txt")" -eq 1 ] || { cat "$work/err.txt"; fail "ulimit -v $kib: not one line"; }
         grep -q "^gammarl: " "$work/err.txt" || { cat "$work/err.txt"; fail "ulimit -v $kib: not gammarl's error"; } ;;
    *) cat "$work/err.txt"; fail "ulimit -v $kib: exit $code (124/137: a hang; 134: an abort)" ;;
  esac
  echo "ulimit -v $kib: exit $code $(head -c 120 "$work/err.txt")"
done
[ $finished = yes ] || fail "no limit let the run finish"
echo "ok"
