#include "gammarl/train/policy.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/discount/schedule.hpp"
#include "gammarl/train/checkpoint.hpp"

namespace gammarl::train {

struct TrainedPolicy::Impl {
  std::unique_ptr<ppo::Ppo> learner;
};

TrainedPolicy::TrainedPolicy(const std::string& run_dir, uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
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
  impl_->learner = std::make_unique<ppo::Ppo>(
      config_.ppo, config_.network, env->observation_space(), env->action_space(), heads, seed);
  impl_->learner->load(checkpoint_);
  impl_->learner->rng().reseed(seed);
}

TrainedPolicy::~TrainedPolicy() = default;

void TrainedPolicy::act(std::span<const float> observations, int64_t count, bool greedy,
                        std::span<int64_t> actions) {
  impl_->learner->act(observations, count, greedy, actions);
}

}  // namespace gammarl::train
