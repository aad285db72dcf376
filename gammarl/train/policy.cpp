#include "gammarl/train/policy.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include <filesystem>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/learner.hpp"

namespace gammarl::train {

TrainedPolicy::TrainedPolicy(const std::string& run_dir, uint64_t seed) {
  const auto config_path = std::filesystem::path(run_dir) / "config.toml";
  config_ = load_run_folder_config(run_dir);
  const auto latest = latest_checkpoint(run_dir);
  if (!latest) throw UsageError(fmt::format("run '{}' has no checkpoint yet", run_dir));
  checkpoint_ = *latest;
  // The network is built from config.toml: one emptied or edited since the run started
  // builds another network, and the checkpoint would fail to load with a message about
  // layers. Compare it with the config the checkpoint recorded, as a resume does.
  const TrainerState state = read_trainer_state(checkpoint_);
  const std::string& recorded = state.config;
  if (!recorded.empty()) {
    const std::vector<std::string> changes = config_changes(recorded, to_toml(config_));
    if (!changes.empty())
      throw UsageError(fmt::format(
          "'{}' differs from the config its checkpoint '{}' was trained with ({}{}): restore it "
          "(the checkpoint's state.bin holds the original)",
          config_path.string(), checkpoint_,
          fmt::join(changes.begin(), changes.begin() + std::min<size_t>(changes.size(), 5), ", "),
          changes.size() > 5 ? fmt::format(" and {} more", changes.size() - 5) : ""));
  }
  const auto env = make_env(config_.env, config_.env_options);
  // Acting needs the agent's network only: its value heads, not the probe critics.
  const auto controller = discount::make_controller(config_.discount);
  if (!state.schedule.empty()) controller->load_state(state.schedule);
  gamma_ = controller->gamma();
  head_ = learning_head(*controller);
  const discount::CriticLayout layout{discount::critic_layout(*controller).heads, 0};
  learner_ = make_learner(config_, env->observation_space(), env->action_space(), layout,
                          /*for_training=*/false);
  try {
    learner_->load(checkpoint_, /*with_replay=*/false);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("cannot load '{}': {}", checkpoint_, e.what()));
  }
  learner_->rng().reseed(seed);
  discrete_ = env->action_space().is_discrete();
  observation_size_ = env->observation_space().size();
  action_size_ = discrete_ ? env->action_space().n() : env->action_space().size();
  values_.resize(static_cast<size_t>(discrete_ ? 0 : action_size_));
}

TrainedPolicy::~TrainedPolicy() = default;

Action TrainedPolicy::act(std::span<const float> observation, bool greedy) {
  if (static_cast<int64_t>(observation.size()) != observation_size_)
    throw UsageError(fmt::format("an observation of {} values for a policy of {} (its run's {})",
                                 observation.size(), observation_size_, config_.env));
  act(observation, 1, greedy, index_, values_);
  return discrete_ ? Action::discrete(index_[0]) : Action::continuous(values_);
}

void TrainedPolicy::act(std::span<const float> observations, int64_t count, bool greedy,
                        std::span<int64_t> discrete, std::span<float> continuous,
                        std::span<float> values, std::span<float> log_probs) {
  if (count < 0 || static_cast<int64_t>(observations.size()) != count * observation_size_)
    throw UsageError(fmt::format("{} observation values for {} observations of {} (the run's {})",
                                 observations.size(), count, observation_size_, config_.env));
  const auto want = [count](std::span<float> s, const char* what) {
    if (!s.empty() && static_cast<int64_t>(s.size()) != count)
      throw std::invalid_argument(fmt::format("{} has room for {}, not {}", what, s.size(), count));
  };
  want(values, "values");
  want(log_probs, "log_probs");
  if (discrete_ ? static_cast<int64_t>(discrete.size()) < count
                : static_cast<int64_t>(continuous.size()) < count * action_size_)
    throw std::invalid_argument(fmt::format("no room for {} actions", count));
  learner_->act(observations, count, greedy, discrete, continuous, ActDetails{head_, values, log_probs});
}

}  // namespace gammarl::train
