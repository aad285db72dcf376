#pragma once
// What both command-line libraries share (cli/main.cpp: the whole program; cli/lite_main.cpp:
// --help, --version and `envs` without LibTorch): the app's global options, its parsing, the
// plug-ins, and running the parsed command with gammarl's exit codes. Exit codes (shown by
// --help, and docs/cli.md): 0 success, 1 runtime failure, 2 bad usage (unknown name, bad
// option or value, malformed file), 3 diverged (a non-finite loss or return), 130 interrupted.
#include <optional>
#include <string>
#include <vector>

#include "gammarl/cli/commands.hpp"

namespace gammarl::cli {

// The program's description, --version, the exit codes' footer, and --plugin (accepted
// before or after the command) into `plugins`.
void configure_app(CLI::App& app, std::vector<std::string>& plugins);

// Parses the command line; an exit code when that already finished the work (--help,
// --version, a usage error), nothing when a command is to run.
std::optional<int> parse(CLI::App& app, int argc, char** argv);

// Loads --plugin's libraries and GAMMARL_PLUGINS', then sets GAMMARL_PLUGINS to all of them
// (absolute paths), so that the processes a command starts (a sweep's runs, a population's
// members, Slurm jobs) load them too. 0, or the usage exit code with the message printed.
int load_plugins(const std::vector<std::string>& given);

// Runs the parsed command; its errors become exit codes with a one-line message.
int run(const std::vector<Command>& commands);

}  // namespace gammarl::cli
