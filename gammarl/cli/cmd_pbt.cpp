// `gammarl pbt --config FILE`: population-based training of the discount (experiments/pbt.hpp).
#include <fmt/core.h>

#include <filesystem>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/experiments/pbt.hpp"

namespace gammarl::cli {
namespace {

struct PbtArgs {
  experiments::PbtOptions options;
  bool quiet = false;
};

int run_pbt_command(PbtArgs& args) {
  experiments::PbtOptions& o = args.options;
  o.executable = std::filesystem::read_symlink("/proc/self/exe").string();
  o.progress = !args.quiet;
  const experiments::PbtResult r = experiments::run_pbt(o);
  if (r.interrupted) {
    fmt::print(stderr, "pbt: stopped after {} rounds; run the same command to continue\n", r.rounds);
    return exit_code::interrupted;
  }
  fmt::print("pbt: {} rounds, {} copies; best member {}: its run is {}\n", r.rounds, r.exploits,
             r.best_member, o.out_dir);
  return exit_code::ok;
}

}  // namespace

Command add_pbt_command(CLI::App& parent) {
  auto args = std::make_shared<PbtArgs>();
  CLI::App* app = parent.add_subcommand("pbt", summary_of("pbt"));
  app->add_option("--config", args->options.config, "Run configuration (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--set", args->options.overrides,
                  "Override a config field, section.key=value (repeatable); pbt.members, "
                  "pbt.interval, ... set the population");
  app->add_option("--out", args->options.out_dir,
                  "Output folder (members in OUT/members; the same command continues it)")
      ->required();
  app->add_option("--jobs", args->options.jobs, "Members trained at once")->check(CLI::Range(1, 1024));
  app->add_flag("--quiet", args->quiet, "No line per round");
  return {app, [args] { return run_pbt_command(*args); }};
}

}  // namespace gammarl::cli
