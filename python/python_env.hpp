#pragma once
// Environments written in Python, trained by gammarl's C++ learners (gammarl.train(env=...)).
//
// A PythonEnv is a gammarl::Env whose reset and step call a Python object with Gymnasium's
// API: reset(seed=None) -> (obs, info), step(action) -> (obs, reward, terminated, truncated,
// info). Each call takes the GIL, so the trainer may step copies from any of its threads
// (they then take turns). The Python side (gammarl/custom_env.py) has already checked the
// object and turned its spaces into gammarl's; register_python_env adds a factory of such
// environments to the global registry under a name the run's config.toml then records.
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>

#include "gammarl/core/space.hpp"

namespace gammarl::python {

struct PythonEnvSpec {
  std::string name;          // the registered name, e.g. "py:CartPole"
  std::string description;   // for `envs`
  pybind11::object factory;  // called with no arguments, returns one environment object
  Space observation_space = Space::discrete(1);
  Space action_space = Space::discrete(1);
  int64_t max_episode_steps = 0;  // 0: the environment truncates on its own, or never
};

// Registers (or replaces) the factory in EnvRegistry::global().
void register_python_env(PythonEnvSpec spec);

}  // namespace gammarl::python
