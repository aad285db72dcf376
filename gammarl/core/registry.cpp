#include "gammarl/core/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "gammarl/core/error.hpp"

namespace gammarl {

EnvRegistry::EnvRegistry(const EnvRegistry& other) {
  std::lock_guard lock(other.mutex_);
  specs_ = other.specs_;
}

void EnvRegistry::add(EnvSpec spec) {
  if (spec.name.empty()) throw std::invalid_argument("an environment needs a name");
  if (!spec.make)
    throw std::invalid_argument(fmt::format("environment '{}' has no factory", spec.name));
  std::lock_guard lock(mutex_);
  if (find_locked(spec.name))
    throw std::invalid_argument(fmt::format("environment '{}' is registered twice", spec.name));
  specs_.push_back(std::move(spec));
}

void EnvRegistry::add_or_replace(EnvSpec spec) {
  if (builtin().find(spec.name))
    throw std::invalid_argument(
        fmt::format("'{}' is a built-in environment: register yours under another name", spec.name));
  {
    std::lock_guard lock(mutex_);
    for (auto& existing : specs_)
      if (existing.name == spec.name) {
        existing = std::move(spec);
        return;
      }
  }
  add(std::move(spec));
}

const EnvSpec* EnvRegistry::find_locked(const std::string& name) const {
  for (const auto& spec : specs_)
    if (spec.name == name) return &spec;
  return nullptr;
}

std::unique_ptr<EnvSpec> EnvRegistry::find(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const EnvSpec* spec = find_locked(name);
  return spec ? std::make_unique<EnvSpec>(*spec) : nullptr;
}

std::unique_ptr<Env> EnvRegistry::make(const std::string& name, const Options& options) const {
  // The factory is copied out so that it runs unlocked: building an environment may take a
  // while (MuJoCo's model) or register another.
  const auto spec = find(name);
  if (!spec)
    throw UsageError(
        fmt::format("unknown environment '{}'; registered: {}", name, fmt::join(names(), ", ")));
  return spec->make(options);
}

std::vector<std::string> EnvRegistry::names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> result;
  for (const auto& spec : specs_) result.push_back(spec.name);
  return result;
}

EnvRegistry& EnvRegistry::global() {
  static EnvRegistry registry(builtin());
  return registry;
}

void register_env(EnvSpec spec) { EnvRegistry::global().add(std::move(spec)); }

std::unique_ptr<Env> make_env(const std::string& name, const Options& options) {
  return EnvRegistry::global().make(name, options);
}

}  // namespace gammarl
