#!/bin/bash
# Keeps the decisive study's finished runs in git, so that a study longer than one session
# (tens of hours on 2 cores) loses no finished run when the machine goes: run folders are
# kept out of git (their checkpoints are large), so each finished run's records, without its
# checkpoints, are saved as one archive under DATA, and restored into OUT where they are missing.
#   scripts/decisive_data.sh save    [OUT] [DATA]   every finished run not saved yet -> DATA
#   scripts/decisive_data.sh restore [OUT] [DATA]   every saved run OUT lacks -> OUT
# Defaults: OUT = runs/paper-decisive, DATA = docs/results/paper-decisive/data.
# A run is finished when its summary.toml exists (the sweep's own test); a restored run is
# skipped by `gammarl sweep`, read by `gammarl report` and scripts/claims.py like any other.
# Each archive also holds binary.txt: the `gammarl --version` of the binary that ran it.
set -euo pipefail
cd "$(dirname "$0")/.."
action=${1:-} out=${2:-runs/paper-decisive} data=${3:-docs/results/paper-decisive/data}
# The files a run writes, less its checkpoints (the report and the claims read no checkpoint).
files=(config.toml summary.toml episodes.csv updates.csv timing.csv train.log frozen_from.toml)

save() {
  local binary=${GAMMARL_BINARY:-runs/bin/gammarl-decisive} saved=0
  for summary in "$out"/*/*/seed*/summary.toml; do
    [ -e "$summary" ] || continue
    local run=${summary%/summary.toml} rel=${summary#"$out"/}
    rel=${rel%/summary.toml}  # EXPERIMENT/STRATEGY/seedN
    local archive="$data/$rel.tar.xz"
    [ -e "$archive" ] && continue
    mkdir -p "$(dirname "$archive")"
    local present=()
    for f in "${files[@]}"; do [ -e "$run/$f" ] && present+=("$f"); done
    [ -e "$run/binary.txt" ] || "$binary" --version > "$run/binary.txt"
    present+=(binary.txt)
    # Written aside, then moved: an interrupted save leaves no half archive to be trusted.
    tar -C "$run" -cf - "${present[@]}" | xz -9 > "$archive.tmp"
    mv "$archive.tmp" "$archive"
    saved=$((saved + 1))
  done
  echo "saved $saved finished run(s) to $data"
}

restore() {
  local restored=0
  [ -d "$data" ] || { echo "nothing to restore: no $data"; return; }
  for archive in "$data"/*/*/seed*.tar.xz; do
    [ -e "$archive" ] || continue
    local rel=${archive#"$data"/}
    rel=${rel%.tar.xz}
    local run="$out/$rel"
    [ -e "$run/summary.toml" ] && continue
    # A partial folder of the same run (stopped mid-training) is replaced by the finished one.
    rm -rf "$run"
    mkdir -p "$run"
    xz -dc "$archive" | tar -C "$run" -xf -
    restored=$((restored + 1))
  done
  echo "restored $restored finished run(s) from $data to $out"
}

case "$action" in
  save) save ;;
  restore) restore ;;
  *) echo "usage: scripts/decisive_data.sh save|restore [OUT] [DATA]" >&2; exit 2 ;;
esac
