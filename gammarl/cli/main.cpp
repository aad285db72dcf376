// gammarl: the command-line program, every command (a library the `gammarl` executable
// loads: see cli/launcher.cpp for why). --help, --version and `envs` are also answered by
// cli/lite_main.cpp, which does not load LibTorch; cli/app.cpp holds what both share.
#include <csignal>
#include <vector>

#include "gammarl/cli/app.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/stop_signal.hpp"
#include "gammarl/dist/collective.hpp"
#include "gammarl/experiments/sweep.hpp"

// Called by the `gammarl` executable (cli/launcher.cpp) once this library is loaded;
// `early_stop` is the signal that arrived while it loaded (0: none).
extern "C" __attribute__((visibility("default"))) int gammarl_cli_main(
    int argc, char** argv, volatile sig_atomic_t* early_stop) {
  namespace cli = gammarl::cli;
  // From here on Ctrl-C and SIGTERM are requests to stop (core/stop_signal): the launcher's
  // handler is replaced first, then what it caught is carried over, so none is lost.
  gammarl::install_stop_handler();
  if (early_stop != nullptr && *early_stop != 0) gammarl::request_stop();
  gammarl::experiments::die_with_parent_if_asked();
  CLI::App app;
  std::vector<std::string> plugins;
  cli::configure_app(app, plugins);
  // In cli/command_list.hpp's order.
  const std::vector<cli::Command> commands = {
      cli::add_envs_command(app),  cli::add_play_command(app),  cli::add_train_command(app),
      cli::add_eval_command(app),  cli::add_sweep_command(app), cli::add_report_command(app),
      cli::add_pbt_command(app),   cli::add_export_command(app),
  };
  if (const auto done = cli::parse(app, argc, argv)) return *done;
  // One of several MPI ranks (mpirun ... gammarl train): an error ends every rank, with its
  // exit code, instead of leaving the others waiting for it.
  const bool several_ranks = gammarl::dist::launched_with_several_ranks();
  if (const int failed = cli::load_plugins(plugins); failed != 0) return failed;
  const int code = cli::run(commands);
  if (several_ranks && code != 0 && code != gammarl::exit_code::interrupted &&
      gammarl::dist::world_started()) {
    try {
      gammarl::dist::world().abort(code);
    } catch (const std::exception&) {  // built without MPI: nothing to end but this process
    }
  }
  return code;
}
