// `gammarl envs`: the registered environments with their spaces.
#include <fmt/core.h>

#include "gammarl/cli/commands.hpp"
#include "gammarl/core/registry.hpp"

namespace gammarl::cli {

Command add_envs_command(CLI::App& parent) {
  CLI::App* app =
      parent.add_subcommand("envs", "List the registered environments and their spaces");
  return {app, [] {
            const EnvRegistry& registry = EnvRegistry::builtin();
            for (const auto& name : registry.names()) {
              const auto env = registry.make(name);
              const EnvSpec* spec = registry.find(name);
              fmt::print("{:<17} {}\n", name, spec->description);
              fmt::print("{:<17}   observation {}\n", "", env->observation_space().to_string());
              fmt::print("{:<17}   action      {}\n", "", env->action_space().to_string());
              if (env->max_episode_steps() > 0)
                fmt::print("{:<17}   episode cap {} steps\n", "", env->max_episode_steps());
              else
                fmt::print("{:<17}   no episode cap\n", "");
            }
            return 0;
          }};
}

}  // namespace gammarl::cli
