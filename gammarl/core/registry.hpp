#pragma once
// Environments by name. Each registered environment has a factory that reads its options
// (checking every one) and a one-line description for `gammarl envs`.
//
// Two registries: builtin() holds gammarl's own environments and never changes; global()
// starts as a copy of it and takes the environments of library users (register_env), of
// CLI plug-ins (`gammarl --plugin`) and of Python (`gammarl.train(env=...)`). Everything
// that builds an environment by name (the trainer, eval, play, sweeps) looks in global().
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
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
  EnvRegistry() = default;
  EnvRegistry(const EnvRegistry& other);
  EnvRegistry& operator=(const EnvRegistry&) = delete;

  // Throws std::invalid_argument if the name is taken, or for an empty name or factory.
  void add(EnvSpec spec);
  // Adds, or replaces the factory of a name already registered by a caller (Python's
  // train(env=...) registers its factory again at each call). Built-in names cannot be
  // replaced: std::invalid_argument.
  void add_or_replace(EnvSpec spec);
  // Throws UsageError for an unknown name (listing the known ones) or a bad option. Safe to
  // call from several threads, also while another registers.
  std::unique_ptr<Env> make(const std::string& name, const Options& options = {}) const;
  // A copy of the spec (nullptr when the name is unknown).
  std::unique_ptr<EnvSpec> find(const std::string& name) const;
  std::vector<std::string> names() const;  // in registration order

  // gammarl's own environments (Tetris, CartPole-v1, Pendulum-v1, the reach tasks, chain).
  static const EnvRegistry& builtin();
  // The built-in environments and every one registered since.
  static EnvRegistry& global();

 private:
  const EnvSpec* find_locked(const std::string& name) const;

  mutable std::mutex mutex_;
  std::deque<EnvSpec> specs_;
};

// Registers an environment for the whole process (EnvRegistry::global().add): train::train,
// eval and the CLI then build it by name. For library users and plug-ins:
//
//   gammarl::register_env({"my-env", "what it is", [](const gammarl::Options& o) {
//     return std::make_unique<MyEnv>(o);
//   }});
void register_env(EnvSpec spec);

// Shorthand for EnvRegistry::global().make(name, options).
std::unique_ptr<Env> make_env(const std::string& name, const Options& options = {});

}  // namespace gammarl
