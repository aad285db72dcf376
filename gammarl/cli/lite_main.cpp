// The part of the command line that needs no LibTorch (libgammarl_cli_lite.so): --help,
// --version and `envs`, answered in milliseconds where the whole program (libgammarl_cli.so)
// spends about half a second starting LibTorch. The launcher (cli/launcher.cpp) loads this
// library only for command lines cli/route.hpp sends here; the other commands appear in
// --help (from cli/command_list.hpp) but run in the whole program.
#include <csignal>
#include <vector>

#include "gammarl/cli/app.hpp"
#include "gammarl/cli/route.hpp"
#include "gammarl/core/stop_signal.hpp"

// Returns kNeedsWholeProgram, before doing anything, for a command line that is not its own.
extern "C" __attribute__((visibility("default"))) int gammarl_cli_lite_main(
    int argc, char** argv, volatile sig_atomic_t* early_stop) {
  namespace cli = gammarl::cli;
  constexpr int kNeedsWholeProgram = -1;
  if (!cli::runs_without_libtorch(argc, argv)) return kNeedsWholeProgram;
  gammarl::install_stop_handler();
  if (early_stop != nullptr && *early_stop != 0) gammarl::request_stop();
  CLI::App app;
  std::vector<std::string> plugins;
  cli::configure_app(app, plugins);
  std::vector<cli::Command> commands;
  for (const cli::CommandInfo& c : cli::kCommands) {
    if (c.name == "envs")
      commands.push_back(cli::add_envs_command(app));
    else  // listed by --help only: the launcher sends these to the whole program
      app.add_subcommand(std::string(c.name), std::string(c.summary))->allow_extras();
  }
  if (const auto done = cli::parse(app, argc, argv)) return *done;
  if (const int failed = cli::load_plugins(plugins); failed != 0) return failed;
  return cli::run(commands);
}
