#!/bin/sh
# Issue 37: `pip install .` offline (Debian's setuptools, --no-build-isolation) into a fresh
# venv made with --system-site-packages (numpy and pytest come from Debian); the installed
# package imports from another folder and passes the Python tests, run against the installed
# copy (no PYTHONPATH, not the build tree). A wheel builds with `python3 -m build
# --no-isolation` and installs into a second venv. The extension comes from this build folder
# (GAMMARL_BUILD_DIR), which CI has just built and tested.
#   pip_install.sh PYTHON BUILD_DIR SOURCE_DIR WORK_DIR
set -u
python=$1 build=$2 src=$3 work=$4
. "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work/elsewhere" || exit 1
unset PYTHONPATH
export GAMMARL_BUILD_DIR="$build" PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1
expect 0 "$python" -m venv --system-site-packages "$work/venv"
expect 0 "$work/venv/bin/pip" install --no-build-isolation "$src"
tail -1 "$work/out.txt"
cd "$work/elsewhere" || exit 1
expect 0 "$work/venv/bin/python" -c "import gammarl, sys; print(gammarl.__file__); sys.exit(not gammarl.__file__.startswith('$work/venv/'))"
cat "$work/out.txt"
expect 0 "$work/venv/bin/python" -m pytest -q -p no:cacheprovider "$src/tests/python"
tail -1 "$work/out.txt"
# The wheel, into a second venv.
expect 0 "$python" -m build --no-isolation --wheel --outdir "$work/dist" "$src"
wheel=$(ls "$work"/dist/gammarl-*.whl) || fail "no wheel: $(cat "$work/out.txt")"
expect 0 "$python" -m venv --system-site-packages "$work/venv2"
expect 0 "$work/venv2/bin/pip" install "$wheel"
expect 0 "$work/venv2/bin/python" -c "import gammarl; print(gammarl.discount.make('fixed', gamma=0.9).gamma)"
grep -q "^0.9$" "$work/out.txt" || fail "the wheel's package: $(cat "$work/out.txt")"
echo "pip_install: all passed ($(basename "$wheel"))"
