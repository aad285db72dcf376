#include "gammarl/train/policy.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/discount/schedule.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/learner.hpp"

namespace gammarl::train {

TrainedPolicy::TrainedPolicy(const std::string& run_dir, uint64_t seed) {
  const auto config_path = std::filesystem::path(run_dir) / "config.toml";
  if (!std::filesystem::exists(config_path))
    throw UsageError(fmt::format("'{}' is not a run directory (no config.toml)", run_dir));
  config_ = load_run_config(config_path.string());
  const auto latest = latest_checkpoint(run_dir);
  if (!latest) throw UsageError(fmt::format("run '{}' has no checkpoint yet", run_dir));
  checkpoint_ = *latest;
  const auto env = make_env(config_.env, config_.env_options);
  const int64_t heads =
      static_cast<int64_t>(discount::make_schedule(config_.discount)->gammas().size());
  learner_ = make_learner(config_, env->observation_space(), env->action_space(), heads,
                          /*for_training=*/false);
  try {
    learner_->load(checkpoint_, /*with_replay=*/false);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("cannot load '{}': {}", checkpoint_, e.what()));
  }
  learner_->rng().reseed(seed);
  discrete_ = env->action_space().is_discrete();
  observation_size_ = env->observation_space().size();
  values_.resize(static_cast<size_t>(discrete_ ? 0 : env->action_space().size()));
}

TrainedPolicy::~TrainedPolicy() = default;

Action TrainedPolicy::act(std::span<const float> observation, bool greedy) {
  if (static_cast<int64_t>(observation.size()) != observation_size_)
    throw UsageError(fmt::format("an observation of {} values for a policy of {} (its run's {})",
                                 observation.size(), observation_size_, config_.env));
  learner_->act(observation, 1, greedy, index_, values_);
  return discrete_ ? Action::discrete(index_[0]) : Action::continuous(values_);
}

}  // namespace gammarl::train
