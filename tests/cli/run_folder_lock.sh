#!/bin/sh
# One training at a time in a run folder (issue 33, items 2 and 9): a second `train --resume`
# of a folder in use exits 2 naming the holder's pid, and the folder is not corrupted (no
# update logged twice); once the first has stopped the run resumes. A read-only run folder,
# or one that cannot be made, is one line and exit 1 (a runtime failure) naming the folder (needs root for the
# read-only mounts; that part is skipped otherwise).
#   run_folder_lock.sh GAMMARL_BINARY CARTPOLE_CONFIG WORK_DIR
set -u
bin=$1 config=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
. "$(dirname "$0")/common.sh"
run=$work/run
expect 130 "$bin" train --config "$config" --set run.total_steps=2000000 --set run.checkpoint_every=4 \
  --out "$run" --quiet --stop-after-updates 2
"$bin" train --resume "$run" --quiet > "$work/first.txt" 2>&1 &
first=$!
# Wait until the first one holds the folder (its pid is in the lock file) and has logged more.
for i in $(seq 1 200); do
  grep -q "pid $first " "$run/.lock" 2>/dev/null && [ "$(wc -l < "$run/updates.csv")" -gt 4 ] && break
  sleep 0.1
done
grep -q "pid $first " "$run/.lock" || { kill $first; fail "the first resume never took the lock"; }
expect 2 "$bin" train --resume "$run" --quiet
grep -q "is in use by another training (pid $first " "$work/out.txt" || { kill $first; cat "$work/out.txt"; fail "the holder is not named"; }
expect 2 "$bin" train --config "$config" --out "$run" --quiet  # not a new run over it either
kill -TERM $first; wait $first
code=$?
[ $code -eq 130 ] || { cat "$work/first.txt"; fail "the first resume exited $code, expected 130"; }
duplicates=$(tail -n +2 "$run/updates.csv" | cut -d, -f1 | sort | uniq -d | wc -l)
[ "$duplicates" -eq 0 ] || fail "$duplicates updates logged twice"
expect 130 "$bin" train --resume "$run" --quiet --stop-after-updates 2
duplicates=$(tail -n +2 "$run/updates.csv" | cut -d, -f1 | sort | uniq -d | wc -l)
[ "$duplicates" -eq 0 ] || fail "$duplicates updates logged twice after the last resume"

if [ "$(id -u)" -ne 0 ] || ! mkdir -p "$work/ro" "$work/rofs" ||
   ! mount --bind "$run" "$work/ro" 2>/dev/null; then
  echo "ok (read-only folders skipped: needs root)"
  exit 0
fi
trap 'umount "$work/ro" 2>/dev/null; umount "$work/rofs" 2>/dev/null' EXIT
mount -o remount,bind,ro "$work/ro" || fail "cannot remount read-only"
expect 1 "$bin" train --resume "$work/ro" --quiet
grep -q "cannot train in '$work/ro': the folder is not writable (Read-only file system)" "$work/out.txt" ||
  { cat "$work/out.txt"; fail "a read-only run folder is not named as such"; }
mount -t tmpfs -o ro tmpfs "$work/rofs" || fail "cannot mount a read-only tmpfs"
expect 1 "$bin" train --config "$config" --out "$work/rofs/new" --quiet
grep -q "cannot create the run folder '$work/rofs/new': Read-only file system" "$work/out.txt" ||
  { cat "$work/out.txt"; fail "an --out on a read-only disk is not named as such"; }
echo "ok"
