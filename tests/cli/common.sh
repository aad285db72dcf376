# Helpers of the command-line tests (sourced; `work` is the test's folder).
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect CODE command...: runs it into $work/out.txt, fails unless it exits CODE
  code=$1; shift
  "$@" > "$work/out.txt" 2>&1
  got=$?
  [ $got -eq "$code" ] || { cat "$work/out.txt"; fail "exit $got, expected $code: $*"; }
}
