#pragma once
// PPO with parallel agents (paper Section 5.1): N environments collect synchronously with
// one shared network (one batched forward pass per step for all of them), and the network
// is updated from all their data at once. The discounts come from the schedule at every
// update; the critic has one value head per discount.
#include <functional>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/algos/ppo/data_parallel.hpp"
#include "gammarl/algos/ppo/fast_actor_critic.hpp"
#include "gammarl/algos/ppo/rollout_advantages.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/discount/measurement.hpp"
#include "gammarl/core/vector_env.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/network_config.hpp"

namespace gammarl::ppo {

// What one update measured (averages over its minibatches).
struct UpdateMetrics {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;  // of the learning discount's value head
  int64_t epochs = 0;             // epochs run (fewer when the KL early stop fires)
  // A(g) of every value head at its discount (gammas[0] first), measured on the rollout
  // before training (ppo/rollout_advantages.hpp).
  discount::Measurement measurement;
};

class Ppo {
 public:
  // `ranks`: the processes of a data-parallel run (ppo/data_parallel.hpp), each with
  // config.num_envs environments; a group of one by default.
  Ppo(const PpoConfig& config, const nn::NetworkConfig& network, const Space& observation_space,
      const Space& action_space, int64_t value_heads, uint64_t seed,
      dist::Collective& ranks = dist::solo_process());

  // Runs rollout_steps steps in every environment with the current policy, recording
  // them for the next update; calls on_episode for each episode that ends.
  // on_episode gets the episode and the rollout step (0-based) it ended in.
  void collect(VectorEnv& envs,
               const std::function<void(const EpisodeRecord&, int64_t step)>& on_episode);

  // Updates the network from the collected rollout. gammas[h] is the discount of value
  // head h; gammas[0] is the one the policy learns with.
  UpdateMetrics update(const std::vector<double>& gammas, double learning_rate);

  // Chooses actions for a batch of observations (N x obs), for evaluation and play.
  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<int64_t> actions);

  // The last collected rollout (valid until the next collect), for probe critics.
  RolloutView rollout() const;
  const RolloutShard& shard() const { return shard_; }
  // The network's parameters, the optimiser's state and the sampler's, hashed: equal on every
  // rank of a data-parallel run.
  uint64_t checksum() const;

  const PpoConfig& config() const { return config_; }
  bool uses_fast_path() const { return fast_ != nullptr; }
  nn::ActorCritic& network() { return network_; }
  Rng& rng() { return rng_; }

  // Network and optimiser state as files in `dir` (model.pt, and optimizer.pt on the LibTorch
  // path or optimizer_fast.pt on the fast path). A LibTorch-path checkpoint loaded by a
  // fast-path learner puts it on the LibTorch path (the run continues as it began).
  void save(const std::string& dir);
  void load(const std::string& dir);

 private:
  torch::Tensor observation_tensor(const float* data, int64_t count) const;
  // Logits (count x A) and values (count x H) of observations, by whichever path is on;
  // the pointers stay valid until the next call.
  std::pair<const float*, const float*> evaluate(const float* observations, int64_t count);
  // One gradient step on the rollout rows `index`, by each path; same maths.
  using MinibatchStats = LossStats;
  MinibatchStats minibatch_torch(std::span<const int64_t> index);
  // `count`: the whole minibatch's size over every rank (index holds this rank's rows).
  MinibatchStats minibatch_fast(std::span<const int64_t> index, int64_t count);

  PpoConfig config_;
  nn::NetworkConfig network_config_;
  std::vector<int64_t> obs_shape_;
  int64_t num_actions_ = 0;
  int64_t obs_size_;
  int64_t value_heads_;
  nn::ActorCritic network_{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<FastActorCritic> fast_;  // set when the config asks for it
  torch::Tensor eval_logits_, eval_values_;       // LibTorch path of evaluate()
  Rng rng_;                                       // action sampling and minibatch shuffling
  dist::Collective* ranks_;
  RolloutShard shard_;
  std::vector<int64_t> local_index_;  // this rank's rows of a minibatch

  // The rollout, time-major (t * N + i); value arrays hold one block of T x N per head.
  int64_t steps_ = 0, envs_ = 0;
  std::vector<float> obs_, log_probs_, rewards_, values_, next_values_;
  std::vector<float> last_values_;                // (H x N): V of where the next rollout starts
  std::vector<std::vector<float>> final_values_;  // per head: V of truncated_finals_
  std::vector<int64_t> actions_;
  std::vector<uint8_t> terminated_, ended_, truncated_;
  std::vector<float> advantages_, returns_;
  std::vector<float> step_log_probs_;
  std::vector<int64_t> truncated_index_;  // rollout rows that ended by truncation
  std::vector<float> truncated_finals_;   // their final observations
  std::vector<float> last_obs_;           // observations the next rollout starts from
  std::vector<int64_t> step_actions_;
  double learning_rate_ = 0.0;
  // Minibatch gathered contiguously for the fast path.
  std::vector<float> mb_obs_, mb_log_probs_, mb_advantages_, mb_returns_, mb_values_;
  std::vector<int64_t> mb_actions_;
};

}  // namespace gammarl::ppo
