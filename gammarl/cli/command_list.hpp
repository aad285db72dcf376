#pragma once
// Every subcommand of `gammarl` with its one-line summary, in --help's order: the one list
// both command-line libraries build their apps from (cli/main.cpp, the whole program; and
// cli/lite_main.cpp, which answers --help, --version and `envs` without loading LibTorch).
#include <stdexcept>
#include <string>
#include <string_view>

namespace gammarl::cli {

struct CommandInfo {
  std::string_view name, summary;
  bool lite;  // runs in the library without LibTorch
};

inline constexpr CommandInfo kCommands[] = {
    {"envs", "List the registered environments and their spaces (with NAME: its options too)",
     true},
    {"play", "Play an environment with a scripted agent; record and replay Tetris games", false},
    {"train", "Train an agent from a TOML config, or resume a run", false},
    {"eval", "Evaluate a trained agent from its run directory", false},
    {"sweep", "Run an experiment: every discount strategy x seed (configs/paper/*.toml)", false},
    {"report",
     "Figures, tables and verdicts from a sweep folder (or a folder of sweeps); or any run "
     "folders side by side: their curves against episodes and env steps, and a table",
     false},
    {"pbt",
     "Population-based training of gamma: [pbt] members at fixed gammas, the bottom quantile "
     "copying the top and perturbing 1 - gamma every pbt.interval updates (docs/discount.md)",
     false},
    {"export", "A trained policy as an ONNX model or a dependency-free C++ header (docs/export.md)",
     false},
};

inline std::string summary_of(std::string_view name) {
  for (const CommandInfo& c : kCommands)
    if (c.name == name) return std::string(c.summary);
  throw std::logic_error("gammarl: no command '" + std::string(name) + "' in cli/command_list.hpp");
}

}  // namespace gammarl::cli
