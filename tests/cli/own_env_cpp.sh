#!/bin/sh
# Issue 37, your environment in C++, two ways, against an installed gammarl: `cmake --install`
# of this build, examples/cpp configured with find_package(gammarl) and built; its
# train_corridor (register_env + train::train) trains; its plug-in trains, is listed and
# sweeps from the installed command line (`--plugin`, GAMMARL_PLUGINS for the sweep's runs);
# a missing file, a library that is not a plug-in and one built for another layout are
# refused with exit 2 and a message naming them.
#   own_env_cpp.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -u
build=$1 src=$2 work=$3
. "$(dirname "$0")/common.sh"
rm -rf "$work" && mkdir -p "$work" || exit 1
prefix="$work/install"
expect 0 cmake --install "$build" --prefix "$prefix"
[ -e "$prefix/lib/cmake/gammarl/gammarlConfig.cmake" ] || fail "no package config installed"
[ -e "$prefix/include/gammarl/core/plugin.hpp" ] || fail "no headers installed"
expect 0 cmake -S "$src/examples/cpp" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix"
expect 0 cmake --build "$work/example"
plugin="$work/example/libcorridor_plugin.so"
bin="$prefix/bin/gammarl"

# The library API.
expect 0 "$work/example/train_corridor" "$work/api"
cat "$work/out.txt"
grep -q "finished: yes" "$work/out.txt" || fail "train_corridor: $(cat "$work/out.txt")"
grep -q '^env = "corridor"' "$work/api/config.toml" || fail "the run does not record its env"

# The plug-in, from the installed command line.
expect 0 "$bin" --plugin "$plugin" envs corridor
grep -q "slip (number, default 0.1)" "$work/out.txt" || fail "envs corridor: $(cat "$work/out.txt")"
expect 0 "$bin" train --plugin "$plugin" --config "$src/examples/cpp/corridor.toml" \
  --set run.total_steps=4096 --out "$work/cli" --quiet
cat "$work/out.txt"
[ -s "$work/cli/summary.toml" ] || fail "the plug-in's run did not finish"
# Without the plug-in its environment is unknown, and the message says what is registered.
expect 2 "$bin" train --config "$src/examples/cpp/corridor.toml" --out "$work/none" --quiet
grep -q "unknown environment 'corridor'" "$work/out.txt" || fail "no plug-in: $(cat "$work/out.txt")"
# A sweep's runs are other processes: they load it through GAMMARL_PLUGINS.
cp "$src/examples/cpp/corridor.toml" "$work/corridor.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
name = "corridor"
config = "corridor.toml"
strategies = ["fixed-0.9", "fixed-0.99"]
seeds = [1]
metric = "return"
[scale.quick]
set = ["run.total_steps=2048"]
TOML
expect 0 "$bin" --plugin "$plugin" sweep "$work/sweep.toml" --jobs 2 --out "$work/sweep"
[ "$(find "$work/sweep" -name summary.toml | wc -l)" -eq 2 ] || fail "sweep: $(cat "$work/out.txt")"

# Any run folders side by side (gammarl report RUN RUN): the table and the curves.
expect 0 "$bin" report "$work/api" "$work/cli" --out "$work/compare"
grep -q "| cli | ppo | corridor | fixed 0.99 | 4096 |" "$work/out.txt" || fail "report: $(cat "$work/out.txt")"
[ "$(wc -l < "$work/compare/runs.csv")" -eq 3 ] && [ -s "$work/compare/curves.png" ] || fail "report files"
# The installed command line draws the arm (a picture in the terminal); chain has none.
expect 0 "$bin" play reach-episodic --agent random --render --fps 0 --episodes 1 --set max_steps=5
grep -q "$(printf '\342\226\200')" "$work/out.txt" || fail "play --render drew no picture"
expect 2 "$bin" play chain --agent random --render
grep -q "'chain' has no picture" "$work/out.txt" || fail "play chain --render: $(cat "$work/out.txt")"

# Refusals.
expect 2 "$bin" --plugin "$work/missing.so" envs
grep -q "plug-in '$work/missing.so' does not exist" "$work/out.txt" || fail "missing: $(cat "$work/out.txt")"
expect 2 "$bin" --plugin "$prefix/bin/libgammarl_cli.so" envs
grep -q "is not a gammarl plug-in" "$work/out.txt" || fail "not a plug-in: $(cat "$work/out.txt")"
cat > "$work/old.cpp" <<'CPP'
#include <gammarl/core/plugin.hpp>
extern "C" __attribute__((visibility("default"))) gammarl::PluginLayout gammarl_plugin_layout() {
  gammarl::PluginLayout layout;
  layout.abi = 0;  // built for another gammarl
  return layout;
}
extern "C" __attribute__((visibility("default"))) void gammarl_plugin_register(gammarl::PluginRegistrar&) {}
CPP
expect 0 c++ -std=c++20 -shared -fPIC -I"$prefix/include" "$work/old.cpp" -o "$work/libold.so"
expect 2 "$bin" --plugin "$work/libold.so" envs
grep -q "was built for ABI 0" "$work/out.txt" || fail "old layout: $(cat "$work/out.txt")"
# Registering a name that is taken (the plug-in twice under two paths).
cp "$plugin" "$work/copy.so"
expect 2 "$bin" --plugin "$plugin" --plugin "$work/copy.so" envs
grep -q "environment 'corridor' is registered twice" "$work/out.txt" || fail "twice: $(cat "$work/out.txt")"
echo "own_env_cpp: all passed"
