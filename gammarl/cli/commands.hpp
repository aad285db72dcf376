#pragma once
// The subcommands of `gammarl`. Each adds itself to the parent app and returns the function
// that runs it once the command line is parsed.
#include <CLI/CLI.hpp>
#include <functional>

namespace gammarl::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_envs_command(CLI::App& parent);
Command add_play_command(CLI::App& parent);
Command add_train_command(CLI::App& parent);
Command add_eval_command(CLI::App& parent);
Command add_sweep_command(CLI::App& parent);
Command add_report_command(CLI::App& parent);

}  // namespace gammarl::cli
