// gammarl: the command-line program (a library the `gammarl` executable loads: see
// cli/launcher.cpp for why). Exit codes (kExitCodes below, shown by --help, and
// docs/cli.md): 0 success, 1 runtime failure, 2 bad usage (unknown name, bad option or value,
// malformed file), 3 diverged (a non-finite loss or return), 130 interrupted.
#include <fmt/core.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/plugin.hpp"
#include "gammarl/core/stop_signal.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/experiments/sweep.hpp"
#include "gammarl/train/build_info.hpp"

namespace {
int run(const std::vector<gammarl::cli::Command>& commands);
int load_plugins(const std::vector<std::string>& given);

}  // namespace

// Called by the `gammarl` executable (cli/launcher.cpp) once this library is loaded;
// `early_stop` is the signal that arrived while it loaded (0: none).
extern "C" __attribute__((visibility("default"))) int gammarl_cli_main(
    int argc, char** argv, volatile sig_atomic_t* early_stop) {
  // From here on Ctrl-C and SIGTERM are requests to stop (core/stop_signal): the launcher's
  // handler is replaced first, then what it caught is carried over, so none is lost.
  gammarl::install_stop_handler();
  if (early_stop != nullptr && *early_stop != 0) gammarl::request_stop();
  gammarl::experiments::die_with_parent_if_asked();
  CLI::App app{"gammarl: deep reinforcement learning with adaptive discount factors"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", [] { return gammarl::train::build_info_text(); },
                       "Print gammarl's version and what it was built with, and exit");
  app.footer(
      "Exit codes: 0 done, 1 runtime failure (a file, the disk, memory), 2 usage error (a "
      "bad name, option, value or file), 3 diverged (a non-finite loss or return), 130 "
      "interrupted (Ctrl-C or SIGTERM: checkpointed, resumable). See docs/cli.md.");
  // Options of the program as a whole, also accepted after the command (gammarl train --plugin).
  app.fallthrough();
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "A shared library that registers environments (GAMMARL_PLUGIN; docs/own-env.md). "
                 "Repeatable; GAMMARL_PLUGINS=a.so:b.so adds more")
      ->type_name("LIB");
  const std::vector<gammarl::cli::Command> commands = {
      gammarl::cli::add_envs_command(app),  gammarl::cli::add_play_command(app),
      gammarl::cli::add_train_command(app), gammarl::cli::add_eval_command(app),
      gammarl::cli::add_sweep_command(app), gammarl::cli::add_report_command(app),
      gammarl::cli::add_pbt_command(app),   gammarl::cli::add_export_command(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    fmt::print("{}", e.what());
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    fmt::print(stderr, "gammarl: error: {}\n", e.what());
    return gammarl::exit_code::usage;
  }
  // One of several MPI ranks (mpirun ... gammarl train): an error ends every rank, with its
  // exit code, instead of leaving the others waiting for it.
  const bool several_ranks = gammarl::dist::launched_with_several_ranks();
  if (const int failed = load_plugins(plugins); failed != 0) return failed;
  const int code = run(commands);
  if (several_ranks && code != 0 && code != gammarl::exit_code::interrupted && gammarl::dist::world_started()) {
    try {
      gammarl::dist::world().abort(code);
    } catch (const std::exception&) {  // built without MPI: nothing to end but this process
    }
  }
  return code;
}

namespace {
// Loads --plugin's libraries and GAMMARL_PLUGINS', then sets GAMMARL_PLUGINS to all of them
// (absolute paths), so that the processes a command starts (a sweep's runs, a population's
// members, Slurm jobs) load them too.
int load_plugins(const std::vector<std::string>& given) {
  std::vector<std::string> all;
  if (const char* listed = std::getenv("GAMMARL_PLUGINS"); listed != nullptr) {
    std::string rest = listed;
    while (!rest.empty()) {
      const size_t colon = rest.find(':');
      if (colon != 0) all.push_back(rest.substr(0, colon));
      rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
    }
  }
  all.insert(all.end(), given.begin(), given.end());
  if (all.empty()) return 0;
  std::string absolute;
  try {
    for (const std::string& path : all) {
      gammarl::load_plugin(path);
      std::error_code ec;
      absolute += (absolute.empty() ? "" : ":") + std::filesystem::absolute(path, ec).string();
    }
  } catch (const gammarl::UsageError& e) {
    fmt::print(stderr, "gammarl: error: {}\n", e.what());
    return gammarl::exit_code::usage;
  }
  setenv("GAMMARL_PLUGINS", absolute.c_str(), 1);
  return 0;
}

int run(const std::vector<gammarl::cli::Command>& commands) {
  try {
    for (const auto& command : commands) {
      if (!command.app->parsed()) continue;
      // Training and sweeps checkpoint on a stop; every other command ends at once (130).
      const std::string name = command.app->get_name();
      if (name != "train" && name != "sweep" && gammarl::exit_at_once_on_stop()) {
        fmt::print(stderr, "gammarl: interrupted\n");
        return gammarl::exit_code::interrupted;
      }
      return command.run();
    }
  } catch (const gammarl::UsageError& e) {
    fmt::print(stderr, "gammarl: error: {}\n", e.what());
    return gammarl::exit_code::usage;
  } catch (const gammarl::DivergedError& e) {
    fmt::print(stderr, "gammarl: diverged: {}\n", e.what());
    return gammarl::exit_code::diverged;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "gammarl: failed: out of memory: lower the run's sizes (num_envs, "
               "sac.buffer_size, rollout_steps, the network widths)\n");
    return gammarl::exit_code::failure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gammarl: failed: {}\n", e.what());
    return gammarl::exit_code::failure;
  }
  return 0;
}
}  // namespace
