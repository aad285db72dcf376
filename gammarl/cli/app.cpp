#include "gammarl/cli/app.hpp"

#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <new>

#include "gammarl/core/build_info.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/plugin.hpp"
#include "gammarl/core/stop_signal.hpp"

namespace gammarl::cli {

void configure_app(CLI::App& app, std::vector<std::string>& plugins) {
  app.description("gammarl: deep reinforcement learning with adaptive discount factors");
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", [] { return gammarl::build_info_text(); },
                       "Print gammarl's version and what it was built with, and exit");
  app.footer(
      "Exit codes: 0 done, 1 runtime failure (a file, the disk, memory), 2 usage error (a "
      "bad name, option, value or file), 3 diverged (a non-finite loss or return), 130 "
      "interrupted (Ctrl-C or SIGTERM: checkpointed, resumable). See docs/cli.md.");
  // Options of the program as a whole, also accepted after the command (gammarl train --plugin).
  app.fallthrough();
  app.add_option("--plugin", plugins,
                 "A shared library that registers environments (GAMMARL_PLUGIN; docs/own-env.md). "
                 "Repeatable; GAMMARL_PLUGINS=a.so:b.so adds more")
      ->type_name("LIB");
}

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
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
  return std::nullopt;
}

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

int run(const std::vector<Command>& commands) {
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
}  // namespace gammarl::cli
