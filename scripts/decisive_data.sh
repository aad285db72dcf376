#!/bin/bash
# Keeps the decisive study's finished runs in git, so that a study longer than one session
# (tens of hours on 2 cores) loses no finished run when the machine goes: run folders are
# kept out of git (their checkpoints are large), so each finished run's records, without its
# checkpoints, are saved as one archive under DATA, and restored into OUT where they are missing.
#   scripts/decisive_data.sh save    [OUT] [DATA]   every finished run not saved yet -> DATA
#   scripts/decisive_data.sh restore [OUT] [DATA]   every saved run OUT lacks -> OUT
#   scripts/decisive_data.sh partial [OUT] [DATA]   runs stopped mid-training -> DATA, each
#       with its latest checkpoint (refused while a sweep or a training holds OUT): for the end
#       of a session, after Ctrl-C has stopped the sweep. Restored like finished runs, the
#       sweep resumes them exactly; the finished run's archive replaces the partial one.
#   scripts/decisive_data.sh check   [OUT]          the binary to continue the study with
#       ($GAMMARL_BINARY, default build/gammarl) retrains the first updates of one finished run
#       per experiment (an adaptive one where there is one) from its config.toml: its
#       updates.csv and episodes.csv must be the start of the saved run's, byte for byte, or,
#       on another machine setup (the same seed rounds differently on some: see the study's
#       README), within a relative 1e-4 in every number (GAMMARL_CHECK_STRICT=1: bytes only).
#       Runs of two trainers that compute differently are not mixed in one study.
# Defaults: OUT = runs/paper-decisive, DATA = docs/results/paper-decisive/data.
# A run is finished when its summary.toml exists (the sweep's own test); a restored run is
# skipped by `gammarl sweep`, read by `gammarl report` and scripts/claims.py like any other.
# summary.toml's [build] table names the binary that trained the run (git commit, libraries).
set -euo pipefail
cd "$(dirname "$0")/.."
action=${1:-} out=${2:-runs/paper-decisive} data=${3:-docs/results/paper-decisive/data}
# The files a run writes, less its checkpoints (the report and the claims read no checkpoint).
files=(config.toml summary.toml episodes.csv updates.csv timing.csv train.log frozen_from.toml)

# Fails when a sweep (EXPERIMENT/.lock) or the run's training (EXPERIMENT/.locks/) holds RUN.
check_unlocked() {  # check_unlocked EXPERIMENT/STRATEGY/seedN
  local rel=$1 experiment=${1%%/*} name=${1#*/}
  for lock in "$out/$experiment/.lock" "$out/$experiment/.locks/${name/\//_}.lock"; do
    if [ -e "$lock" ] && ! flock -n "$lock" true; then
      echo "'$out/$rel' is in use by a sweep or a training: stop it first (Ctrl-C)" >&2
      return 1
    fi
  done
}

# The names of RUN's records that exist, one a line.
records() {  # records RUN
  for f in "${files[@]}"; do [ -e "$1/$f" ] && echo "$f"; done
  return 0
}

# Writes ARCHIVE from the files of RUN listed after it; aside first, then moved: an
# interrupted save leaves no half archive to be trusted.
pack() {  # pack ARCHIVE RUN FILE...
  local archive=$1 run=$2
  shift 2
  mkdir -p "$(dirname "$archive")"
  tar -C "$run" -cf - "$@" | xz -9 > "$archive.tmp"
  mv "$archive.tmp" "$archive"
}

# Replaces RUN by the contents of ARCHIVE, unpacked aside first: an interrupted restore never
# leaves a summary.toml (or a checkpoints/latest) beside a cut-off episodes.csv.
unpack() {  # unpack ARCHIVE RUN
  local archive=$1 run=$2
  rm -rf "$run.restoring"
  mkdir -p "$run.restoring"
  xz -dc "$archive" | tar -C "$run.restoring" -xf -
  rm -rf "$run"
  mv "$run.restoring" "$run"
}

save() {
  local saved=0
  for summary in "$out"/*/*/seed*/summary.toml; do
    [ -e "$summary" ] || continue
    local run=${summary%/summary.toml} rel=${summary#"$out"/}
    rel=${rel%/summary.toml}  # EXPERIMENT/STRATEGY/seedN
    rm -f "$data/$rel.partial.tar.xz"  # finished now: its stopped state is history
    [ -e "$data/$rel.tar.xz" ] && continue
    mapfile -t present < <(records "$run")
    pack "$data/$rel.tar.xz" "$run" "${present[@]}"
    saved=$((saved + 1))
  done
  echo "saved $saved finished run(s) to $data"
}

# Checkpoints larger than this are not kept in git (SAC's replay buffer: tens of MB and more).
limit_mb=${GAMMARL_PARTIAL_LIMIT_MB:-16}

partial() {
  local saved=0 skipped=0
  for latest in "$out"/*/*/seed*/checkpoints/latest; do
    [ -e "$latest" ] || continue
    local run=${latest%/checkpoints/latest} rel=${latest#"$out"/}
    rel=${rel%/checkpoints/latest}  # EXPERIMENT/STRATEGY/seedN
    [ -e "$run/summary.toml" ] && continue
    check_unlocked "$rel"  # a running training could rotate the checkpoint while it is read
    local checkpoint
    checkpoint=checkpoints/$(cat "$latest")
    [ -d "$run/$checkpoint" ] || { echo "'$latest' names a missing checkpoint" >&2; exit 1; }
    local mb=$(( $(du -sb "$run/$checkpoint" | cut -f1) / 1048576 ))
    if [ "$mb" -ge "$limit_mb" ]; then
      echo "left out $rel: its checkpoint is $mb MB (GAMMARL_PARTIAL_LIMIT_MB=$limit_mb)"
      skipped=$((skipped + 1))
      continue
    fi
    mapfile -t present < <(records "$run")
    pack "$data/$rel.partial.tar.xz" "$run" "${present[@]}" "$checkpoint" checkpoints/latest
    saved=$((saved + 1))
  done
  echo "saved $saved stopped run(s) with their checkpoints to $data ($skipped left out)"
}

restore() {
  local restored=0 resumed=0
  [ -d "$data" ] || { echo "nothing to restore: no $data"; return; }
  for archive in "$data"/*/*/seed*.tar.xz; do
    [ -e "$archive" ] || continue
    local rel=${archive#"$data"/} kind=finished
    case "$rel" in
      *.partial.tar.xz) rel=${rel%.partial.tar.xz} kind=stopped ;;
      *) rel=${rel%.tar.xz} ;;
    esac
    local run="$out/$rel"
    [ -e "$run/summary.toml" ] && continue
    if [ $kind = stopped ]; then
      # Only where no finished archive exists and this machine has no checkpoint of its own.
      [ -e "$data/$rel.tar.xz" ] || [ -e "$run/checkpoints/latest" ] && continue
    fi
    check_unlocked "$rel"
    unpack "$archive" "$run"
    if [ $kind = stopped ]; then resumed=$((resumed + 1)); else restored=$((restored + 1)); fi
  done
  echo "restored $restored finished run(s) and $resumed stopped one(s) from $data to $out"
}

check() {
  local binary=${GAMMARL_BINARY:-build/gammarl} updates=${GAMMARL_CHECK_UPDATES:-4} checked=0
  for experiment_dir in "$out"/*/; do
    local run=""
    for summary in "$experiment_dir"adaptive/seed*/summary.toml "$experiment_dir"*/seed*/summary.toml; do
      [ -e "$summary" ] && { run=${summary%/summary.toml}; break; }
    done
    [ -n "$run" ] || continue
    local tmp
    tmp=$(mktemp -d)
    local code=0
    "$binary" train --config "$run/config.toml" --out "$tmp/run" --stop-after-updates "$updates" \
      --quiet > "$tmp/train.txt" 2>&1 || code=$?
    if [ $code -ne 130 ]; then
      echo "check: retraining '$run' for $updates updates exited $code, expected 130:" >&2
      tail -3 "$tmp/train.txt" >&2
      rm -rf "$tmp"
      exit 1
    fi
    local how="byte for byte"
    for f in updates.csv episodes.csv; do
      local size
      size=$(stat -c %s "$tmp/run/$f")
      head -c "$size" "$run/$f" | cmp -s - "$tmp/run/$f" && continue
      if [ "${GAMMARL_CHECK_STRICT:-0}" != 1 ] && agree "$run/$f" "$tmp/run/$f"; then
        how="within a relative 1e-4, not byte for byte (another machine setup?)"
        continue
      fi
      echo "check: '$binary' trains '$run' differently from the binary that ran it" \
           "($f of its first $updates updates differs; that binary: git $(sed -n 's/^git = "\(.*\)"/\1/p' "$run/summary.toml")):" \
           "continue the study with that build, or start a new one" >&2
      rm -rf "$tmp"
      exit 1
    done
    rm -rf "$tmp"
    echo "check: '$binary' retrains the start of '$run' $how"
    checked=$((checked + 1))
  done
  echo "check: $checked saved run(s) retrained"
}

# Whether the rows of NEW (a fresh run's first updates) equal the first rows of SAVED, every
# number within a relative 1e-4 (and an absolute 1e-6 near 0), every other cell exactly.
agree() {  # agree SAVED NEW
  /usr/bin/python3 - "$1" "$2" << 'PY'
import csv, itertools, math, sys
saved, new = (list(csv.reader(open(p))) for p in sys.argv[1:3])
if len(new) > len(saved) or saved[0] != new[0]:
    sys.exit(1)
if any(len(r) != len(s) for r, s in zip(saved, new)):
    sys.exit(1)
for a, b in itertools.chain.from_iterable(zip(r, s) for r, s in zip(saved, new)):
    if a == b:
        continue
    try:
        x, y = float(a), float(b)
    except ValueError:
        sys.exit(1)
    if not math.isclose(x, y, rel_tol=1e-4, abs_tol=1e-6):
        sys.exit(1)
PY
}

case "$action" in
  save) save ;;
  restore) restore ;;
  partial) partial ;;
  check) check ;;
  *) echo "usage: scripts/decisive_data.sh save|restore|partial|check [OUT] [DATA]" >&2; exit 2 ;;
esac
