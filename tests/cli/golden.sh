#!/bin/sh
# The golden runs of tests/golden/cases.txt: each must give the committed episodes.csv and
# updates.csv byte for byte. Usage: golden.sh GAMMARL SOURCE_DIR WORK [--update]
# --update (by hand only, after a change meant to alter behaviour) rewrites the golden files.
gammarl=$1 source=$2 work=$3 mode=${4:-check}
. "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
failed=0
grep -v '^#' "$source/tests/golden/cases.txt" | grep -v '^ *$' > "$work/cases"
while IFS='|' read -r name base sets; do
  name=$(echo $name) base=$(echo $base)
  sets_args=""
  for s in $sets; do sets_args="$sets_args --set $s"; done
  # shellcheck disable=SC2086
  "$gammarl" train --config "$source/$base" $sets_args --out "$work/$name" --quiet \
      > "$work/$name.log" 2>&1 || { cat "$work/$name.log"; fail "$name: training failed"; }
  golden="$source/tests/golden/$name"
  for f in episodes.csv updates.csv; do
    if [ "$mode" = "--update" ]; then
      mkdir -p "$golden" && cp "$work/$name/$f" "$golden/$f"
    elif ! cmp -s "$work/$name/$f" "$golden/$f"; then
      echo "FAIL: $name/$f differs from the golden file; first differing lines:"
      diff "$golden/$f" "$work/$name/$f" | head -6
      failed=1
    fi
  done
  echo "$name: $(wc -l < "$work/$name/updates.csv") update rows, $(wc -l < "$work/$name/episodes.csv") episode rows"
done < "$work/cases"
[ $failed -eq 0 ] || fail "golden runs differ (a change meant to alter behaviour: golden.sh ... --update)"
echo "all golden runs equal their files"
