// The built-in environments and their options.
#include <memory>

#include "gammarl/core/registry.hpp"
#include "gammarl/envs/classic/cartpole.hpp"
#include "gammarl/envs/classic/pendulum.hpp"
#include "gammarl/envs/chain/chain.hpp"
#include "gammarl/envs/manipulator/reach_env.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"

namespace gammarl {
namespace {

EnvRegistry make_builtin() {
  EnvRegistry registry;
  registry.add({"tetris", "Tetris, compound actions (the paper's 36 at width 10), two-image state (paper 5.1)",
                [](const Options& options) {
                  return std::make_unique<tetris::TetrisEnv>(
                      tetris::TetrisRules::from_options(options));
                }});
  registry.add({"CartPole-v1", "Gymnasium CartPole-v1 (options: time step, noise, episode length)",
                [](const Options& options) {
                  return std::make_unique<classic::CartPole>(
                      classic::CartPoleConfig::from_options(options));
                }});
  registry.add({"Pendulum-v1", "Gymnasium Pendulum-v1 (options: time step, torque, noise, episode length)",
                [](const Options& options) {
                  return std::make_unique<classic::Pendulum>(
                      classic::PendulumConfig::from_options(options));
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
  registry.add({"chain", "NChain (Gym's NChain-v0): go back for a little now, or forward for more later",
                [](const Options& options) {
                  return std::make_unique<chain::Chain>(chain::ChainConfig::from_options(options));
                }});
  return registry;
}

}  // namespace

const EnvRegistry& EnvRegistry::builtin() {
  static const EnvRegistry registry = make_builtin();
  return registry;
}

}  // namespace gammarl
