#!/bin/sh
# A full disk (a 256 KiB tmpfs): `gammarl train` stops with one line naming the file and
# "No space left on device", exit 1; the last complete checkpoint stays intact, and the run,
# copied to a disk with room, resumes to exactly the uninterrupted run's metrics.
# Needs root (mount); without it the test is skipped (exit 77).
#   disk_full.sh GAMMARL_BINARY CONFIG WORK_DIR
set -u
bin=$1 config=$2 work=$3
rm -rf "$work" && mkdir -p "$work/disk" || exit 1
if ! mount -t tmpfs -o size=256k tmpfs "$work/disk" 2>/dev/null; then
  echo "SKIP: cannot mount a tmpfs here (needs root)"
  exit 77
fi
trap 'umount "$work/disk"' EXIT
fail() { echo "FAIL: $*"; cat "$work/err.txt"; exit 1; }
set -- --set run.total_steps=20480 --set run.checkpoint_every=5 --quiet
"$bin" train --config "$config" "$@" --out "$work/disk/run" > "$work/out.txt" 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 1 ] || fail "exit code $rc, expected 1"
[ "$(wc -l < "$work/err.txt")" -eq 1 ] || fail "the error is not one line"
grep -q "No space left on device" "$work/err.txt" || fail "no 'No space left on device'"
grep -q "$work/disk/run/" "$work/err.txt" || fail "the error names no file of the run"
cp "$work/err.txt" "$work/full.txt"; cp -r "$work/disk/run" "$work/run" || exit 1
"$bin" train --resume "$work/run" --quiet > /dev/null 2> "$work/err.txt" || fail "resume failed"
test -e "$work/run/summary.toml" || fail "the resumed run did not finish"
"$bin" train --config "$config" "$@" --out "$work/whole" > /dev/null 2>&1 || fail "reference run"
cmp -s "$work/run/episodes.csv" "$work/whole/episodes.csv" || fail "episodes.csv differs"
cmp -s "$work/run/updates.csv" "$work/whole/updates.csv" || fail "updates.csv differs"
echo "ok: $(cat "$work/full.txt")"
