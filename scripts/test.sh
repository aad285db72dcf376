#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (ctest). CI runs this.
#   scripts/test.sh             Release build in build/ (CI)
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in
#                               build-sanitize/, the same suite (docs/reliability.md: ~how long)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
if [ "${1:-}" = "--sanitize" ]; then
  # The Python package is left out: a sanitized extension needs libasan preloaded into python.
  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGAMMARL_BUILD_PYTHON=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  cmake --build build-sanitize -j "$(nproc)"
  # LibTorch and OpenBLAS are not instrumented: leaks inside them are not ours to report.
  export ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:halt_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)"
  exit
fi
[ $# -eq 0 ] || { echo "usage: scripts/test.sh [--sanitize]" >&2; exit 2; }
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
