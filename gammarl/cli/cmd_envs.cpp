// `gammarl envs [NAME]`: the registered environments with their spaces; with a name, also
// every option it takes (type, default, allowed values, what it does), as recorded by the
// option reads that check them (core/options.hpp, OptionRecorder).
#include <fmt/core.h>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/options.hpp"
#include "gammarl/core/registry.hpp"

namespace gammarl::cli {
namespace {

void print_env(const std::string& name, const Env& env, const EnvSpec& spec) {
  fmt::print("{:<17} {}\n", name, spec.description);
  fmt::print("{:<17}   observation {}\n", "", env.observation_space().to_string());
  fmt::print("{:<17}   action      {}\n", "", env.action_space().to_string());
  if (env.max_episode_steps() > 0)
    fmt::print("{:<17}   episode cap {} steps\n", "", env.max_episode_steps());
  else
    fmt::print("{:<17}   no episode cap\n", "");
}

int describe(const std::string& name) {
  const EnvRegistry& registry = EnvRegistry::global();
  OptionRecorder recorder;
  const auto env = registry.make(name);  // throws UsageError naming the known environments
  print_env(name, *env, *registry.find(name));
  if (recorder.options().empty()) {
    fmt::print("\noptions: none\n");
    return 0;
  }
  fmt::print("\noptions (--set key=value to play; [env] or --set env.key=value to train):\n");
  for (const OptionInfo& o : recorder.options()) {
    fmt::print("  {} ({}, default {})\n", o.key, o.type,
               o.default_value.empty() ? "empty" : o.default_value);
    fmt::print("      {}; {}\n", o.doc, o.allowed);
  }
  return 0;
}

}  // namespace

Command add_envs_command(CLI::App& parent) {
  auto name = std::make_shared<std::string>();
  CLI::App* app = parent.add_subcommand("envs", summary_of("envs"));
  app->add_option("name", *name, "An environment: its spaces and every option it takes");
  return {app, [name] {
            if (!name->empty()) return describe(*name);
            const EnvRegistry& registry = EnvRegistry::global();
            for (const auto& n : registry.names()) print_env(n, *registry.make(n), *registry.find(n));
            fmt::print("\noptions of one: gammarl envs NAME\n");
            return 0;
          }};
}

}  // namespace gammarl::cli
