#include "gammarl/core/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "gammarl/core/error.hpp"

namespace gammarl {

void EnvRegistry::add(EnvSpec spec) {
  if (find(spec.name))
    throw std::invalid_argument(fmt::format("environment '{}' is registered twice", spec.name));
  specs_.push_back(std::move(spec));
}

const EnvSpec* EnvRegistry::find(const std::string& name) const {
  for (const auto& spec : specs_)
    if (spec.name == name) return &spec;
  return nullptr;
}

std::unique_ptr<Env> EnvRegistry::make(const std::string& name, const Options& options) const {
  const EnvSpec* spec = find(name);
  if (!spec)
    throw UsageError(
        fmt::format("unknown environment '{}'; registered: {}", name, fmt::join(names(), ", ")));
  return spec->make(options);
}

std::vector<std::string> EnvRegistry::names() const {
  std::vector<std::string> result;
  for (const auto& spec : specs_) result.push_back(spec.name);
  return result;
}

std::unique_ptr<Env> make_env(const std::string& name, const Options& options) {
  return EnvRegistry::builtin().make(name, options);
}

}  // namespace gammarl
