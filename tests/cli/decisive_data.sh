#!/bin/sh
# scripts/decisive_data.sh: a sweep's finished runs saved without their checkpoints, the run
# folders deleted (a new machine), then restored: the same sweep command runs nothing again,
# and the restored records equal the originals byte for byte. A run stopped mid-training is
# saved only by `partial`, with its checkpoint, and resumed after restore equals the
# uninterrupted run byte for byte.
#   decisive_data.sh GAMMARL_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
. "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" || exit 1
cp "$src/tests/fixtures/tiny_ppo_cartpole.toml" "$work/tiny.toml" || exit 1
cat > "$work/sweep.toml" <<'TOML'
[sweep]
name = "data"
config = "tiny.toml"
strategies = ["fixed-0.9", "adaptive"]
seeds = [1, 2]
metric = "return"
set = ["run.env_threads=1"]
[scale.quick]
set = ["run.total_steps=4096"]
TOML
data="$work/data" out="$work/out"
expect 0 "$bin" sweep "$work/sweep.toml" --jobs 2 --out "$out/exp"
# A run stopped mid-training (no summary.toml) is not finished: `save` must leave it out.
stopped="$out/exp/fixed-0.9/seed3"
one="--config $work/tiny.toml --set run.total_steps=4096 --seed 3 --quiet"
expect 130 "$bin" train $one --out "$stopped" --stop-after-updates 2
expect 0 "$bin" train $one --out "$work/uninterrupted"
expect 0 bash "$src/scripts/decisive_data.sh" save "$out" "$data"
grep -q "saved 4 finished" "$work/out.txt" || fail "save: $(cat "$work/out.txt")"
[ "$(find "$data" -name '*.tar.xz' | wc -l)" -eq 4 ] || fail "not 4 archives: $(find "$data")"
[ -e "$data/exp/fixed-0.9/seed3.tar.xz" ] && fail "an unfinished run was saved"
xz -dc "$data/exp/adaptive/seed1.tar.xz" | tar -tf - > "$work/list.txt" || fail "unreadable archive"
grep -q checkpoints "$work/list.txt" && fail "an archive holds checkpoints"
grep -q "^summary.toml$" "$work/list.txt" || fail "no summary.toml in the archive"
# Saving again saves nothing new.
expect 0 bash "$src/scripts/decisive_data.sh" save "$out" "$data"
grep -q "saved 0 finished" "$work/out.txt" || fail "second save: $(cat "$work/out.txt")"
# `partial` is refused while a sweep holds the folder, then saves the stopped run.
expect 1 flock "$out/exp/.lock" bash "$src/scripts/decisive_data.sh" partial "$out" "$data"
grep -q "in use" "$work/out.txt" || fail "partial under a lock: $(cat "$work/out.txt")"
expect 0 bash "$src/scripts/decisive_data.sh" partial "$out" "$data"
grep -q "saved 1 stopped" "$work/out.txt" || fail "partial: $(cat "$work/out.txt")"
[ -e "$data/exp/fixed-0.9/seed3.partial.tar.xz" ] || fail "no partial archive: $(find "$data")"
mv "$out" "$work/original"
mkdir -p "$out/exp/adaptive/seed2" && echo "half" > "$out/exp/adaptive/seed2/episodes.csv"
expect 0 bash "$src/scripts/decisive_data.sh" restore "$out" "$data"
grep -q "restored 4 finished run(s) and 1 stopped" "$work/out.txt" || fail "restore: $(cat "$work/out.txt")"
for run in fixed-0.9/seed1 fixed-0.9/seed2 adaptive/seed1 adaptive/seed2; do
  for f in config.toml summary.toml episodes.csv updates.csv; do
    cmp -s "$work/original/exp/$run/$f" "$out/exp/$run/$f" || fail "$run/$f differs after restore"
  done
done
expect 0 "$bin" sweep "$work/sweep.toml" --jobs 2 --out "$out/exp"
grep -q "0 finished now, 4 finished before" "$work/out.txt" || fail "the sweep ran again: $(cat "$work/out.txt")"
for run in fixed-0.9/seed1 fixed-0.9/seed2 adaptive/seed1 adaptive/seed2; do
  [ -d "$out/exp/$run/checkpoints" ] && fail "the restored $run was trained again"
done
# An interrupted restore leaves no half-restored run behind that would pass as finished.
[ -z "$(find "$out" -name '*.restoring')" ] || fail "a .restoring folder was left behind"
# The binary retrains the start of a saved run byte for byte; a run whose trainer differs
# (here: its config edited, as a changed learner would change its numbers) is refused.
GAMMARL_BINARY=$bin expect 0 bash "$src/scripts/decisive_data.sh" check "$out"
grep -q "retrains the start of .* byte for byte" "$work/out.txt" || fail "check: $(cat "$work/out.txt")"
mkdir -p "$work/edited/exp" && cp -r "$out/exp/adaptive" "$work/edited/exp/"
sed -i 's/^learning_rate = .*/learning_rate = 0.000123/' "$work/edited/exp/adaptive/seed1/config.toml"
GAMMARL_BINARY=$bin expect 1 bash "$src/scripts/decisive_data.sh" check "$work/edited"
grep -q "trains .* differently" "$work/out.txt" || fail "check of an edited run: $(cat "$work/out.txt")"
# Another CPU's rounding: the saved run's numbers off by a relative 1e-6 pass (not byte for
# byte); off by 1e-3 they do not; GAMMARL_CHECK_STRICT=1 takes byte for byte only.
mkdir -p "$work/rounded/exp" && cp -r "$out/exp/adaptive" "$work/rounded/exp/"
rounded="$work/rounded/exp/adaptive/seed1/updates.csv"
cp "$rounded" "$work/updates.orig"
scale_value_loss() {  # the saved updates.csv with its value_loss column times (1 + $1)
  python3 -c "
import csv, sys
rows = list(csv.reader(open('$work/updates.orig')))
out = csv.writer(open('$rounded', 'w', newline=''), lineterminator='\n')
out.writerow(rows[0])
for r in rows[1:]:
    out.writerow([repr(float(c) * (1 + float(sys.argv[1]))) if i == 5 and c else c for i, c in enumerate(r)])
" "$1"
}
scale_value_loss 1e-6
GAMMARL_BINARY=$bin expect 0 bash "$src/scripts/decisive_data.sh" check "$work/rounded"
grep -q "within a relative 1e-4, not byte for byte" "$work/out.txt" || fail "check of a rounded run: $(cat "$work/out.txt")"
GAMMARL_CHECK_STRICT=1 GAMMARL_BINARY=$bin expect 1 bash "$src/scripts/decisive_data.sh" check "$work/rounded"
scale_value_loss 1e-3
GAMMARL_BINARY=$bin expect 1 bash "$src/scripts/decisive_data.sh" check "$work/rounded"
# A machine's own checkpoint of a stopped run is not replaced by the archived one.
cp -r "$stopped" "$work/stopped_here" && echo "mine" >> "$stopped/train.log"
expect 0 bash "$src/scripts/decisive_data.sh" restore "$out" "$data"
grep -q "restored 0 finished run(s) and 0 stopped" "$work/out.txt" || fail "restore over a checkpoint: $(cat "$work/out.txt")"
tail -1 "$stopped/train.log" | grep -q "^mine$" || fail "a local checkpointed run was replaced"
# The stopped run resumes from its restored checkpoint (as the sweep does, `train --resume`):
# the uninterrupted run, byte for byte.
expect 0 "$bin" train --resume "$stopped" --quiet
for f in episodes.csv updates.csv; do
  cmp -s "$stopped/$f" "$work/uninterrupted/$f" || fail "the restored, resumed run's $f differs"
done
# Once finished, its archive replaces the partial one.
expect 0 bash "$src/scripts/decisive_data.sh" save "$out" "$data"
[ -e "$data/exp/fixed-0.9/seed3.tar.xz" ] || fail "the finished run was not saved"
[ -e "$data/exp/fixed-0.9/seed3.partial.tar.xz" ] && fail "the partial archive was kept"
echo "ok"
