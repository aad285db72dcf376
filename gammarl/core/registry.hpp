#pragma once
// Environments by name. Each registered environment has a factory that reads its options
// (checking every one) and a one-line description for `gammarl envs`.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gammarl/core/env.hpp"
#include "gammarl/core/options.hpp"

namespace gammarl {

struct EnvSpec {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Env>(const Options&)> make;
};

class EnvRegistry {
 public:
  // Throws std::invalid_argument if the name is taken.
  void add(EnvSpec spec);
  // Throws UsageError for an unknown name (listing the known ones) or a bad option.
  std::unique_ptr<Env> make(const std::string& name, const Options& options = {}) const;
  const EnvSpec* find(const std::string& name) const;
  std::vector<std::string> names() const;  // in registration order

  // The registry with every built-in environment (Tetris, CartPole-v1, Pendulum-v1).
  static const EnvRegistry& builtin();

 private:
  std::vector<EnvSpec> specs_;
};

// Shorthand for EnvRegistry::builtin().make(name, options).
std::unique_ptr<Env> make_env(const std::string& name, const Options& options = {});

}  // namespace gammarl
