// The built-in environments and their options.
#include <memory>

#include "gammarl/core/registry.hpp"
#include "gammarl/envs/classic/cartpole.hpp"
#include "gammarl/envs/classic/pendulum.hpp"
#include "gammarl/envs/manipulator/reach_env.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"

namespace gammarl {
namespace {

// The classic environments take no options; reject any, naming the environment.
template <typename E>
std::unique_ptr<Env> make_optionless(const Options& options, const char* name) {
  OptionReader(options, name).finish();
  return std::make_unique<E>();
}

EnvRegistry make_builtin() {
  EnvRegistry registry;
  registry.add({"tetris", "Tetris, compound actions (the paper's 36 at width 10), two-image state (paper 5.1)",
                [](const Options& options) {
                  return std::make_unique<tetris::TetrisEnv>(
                      tetris::TetrisRules::from_options(options));
                }});
  registry.add({"CartPole-v1", "Gymnasium CartPole-v1 (validation)", [](const Options& options) {
                  return make_optionless<classic::CartPole>(options, "CartPole-v1");
                }});
  registry.add({"Pendulum-v1", "Gymnasium Pendulum-v1 (validation)", [](const Options& options) {
                  return make_optionless<classic::Pendulum>(options, "Pendulum-v1");
                }});
  registry.add({"reach-episodic", "6-DOF arm path planning, one goal per episode (paper 5.2)",
                [](const Options& options) {
                  return std::make_unique<manipulator::ReachEnv>(
                      manipulator::ReachConfig::from_options(options, false));
                }});
  registry.add({"reach-continuing",
                "6-DOF arm path planning, a new goal on arrival until a collision (paper 5.2)",
                [](const Options& options) {
                  return std::make_unique<manipulator::ReachEnv>(
                      manipulator::ReachConfig::from_options(options, true));
                }});
  return registry;
}

}  // namespace

const EnvRegistry& EnvRegistry::builtin() {
  static const EnvRegistry registry = make_builtin();
  return registry;
}

}  // namespace gammarl
