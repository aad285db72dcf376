#pragma once
// PPO with parallel agents (paper Section 5.1): N environments collect synchronously with
// one shared network (one batched forward pass per step for all of them), and the network
// is updated from all their data at once. The discounts come from the schedule at every
// update; the critic has one value head per discount.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/algos/ppo/data_parallel.hpp"
#include "gammarl/algos/ppo/fast_actor_critic.hpp"
#include "gammarl/algos/ppo/normalization.hpp"
#include "gammarl/algos/ppo/rollout_advantages.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/discount/measurement.hpp"
#include "gammarl/core/vector_env.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/network_config.hpp"

namespace gammarl::ppo {

// What one update measured (averages over its minibatches).
struct UpdateMetrics {
  LossStats loss;  // policy, value, entropy, approx_kl, clip_fraction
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
  // The policy learns from head `learning_head`'s advantages (0: gammas[0]).
  // meta_advantages (T N, this rollout's A' at a reference discount, from a critic of its
  // own): also measure the one-step meta-gradient of the discount (ppo/meta_gradient.hpp) into
  // measurement.meta_gradient (from the previous update's trace; none at the first) and keep
  // this update's trace for the next. Needs one value head; one process.
  UpdateMetrics update(const std::vector<double>& gammas, double learning_rate,
                       int64_t learning_head = 0, std::span<const float> meta_advantages = {});

  // Chooses actions for a batch of observations (N x obs), for evaluation and play: indices
  // (discrete), or count x D values clipped to the action space (continuous; `greedy`: the
  // Gaussian's means). Where given (count values each), also the value head `head`'s value
  // of each observation and the log-probability of the action chosen (continuous: of the
  // unclipped sample, as training takes it).
  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<int64_t> actions, std::span<float> values = {}, int64_t head = 0,
           std::span<float> log_probs = {});
  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<float> actions, std::span<float> values = {}, int64_t head = 0,
           std::span<float> log_probs = {});
  bool continuous() const { return gaussian_; }
  // The discount the reward normalisation's running returns use (ppo.normalize_rewards):
  // the learner sets the learning discount before each collect.
  void set_reward_discount(double gamma) { reward_gamma_ = gamma; }
  const Normalizer& normalizer() const { return normalizer_; }

  // The last collected rollout (valid until the next collect), for probe critics.
  RolloutView rollout() const;
  std::span<const int64_t> actions() const { return actions_; }  // the last rollout's (T N)
  // The last rollout's Gaussian samples, unclipped (T N x D; continuous policies).
  std::span<const float> continuous_actions() const { return continuous_actions_; }
  const RolloutShard& shard() const { return shard_; }
  // The network's parameters, the optimiser's state and the sampler's, hashed: equal on every
  // rank of a data-parallel run.
  uint64_t checksum() const;

  const PpoConfig& config() const { return config_; }
  Rng& rng() { return rng_; }

  // The meta-gradient's trace dtheta/dgamma of the last update (empty: none).
  const std::vector<float>& meta_trace() const { return meta_trace_; }

  // Network and optimiser state as files in `dir` (model.pt, optimizer_fast.pt; meta_trace.pt
  // while there is a trace). A checkpoint
  // of the LibTorch training path (optimizer.pt; removed in issue 35) is refused, naming the
  // build that resumes it.
  void save(const std::string& dir);
  void load(const std::string& dir);

 private:
  // (Re)binds the fast path to network_'s parameter tensors.
  void bind();
  // Logits (count x A) and values (count x H) of observations; valid until the next call.
  std::pair<const float*, const float*> evaluate(const float* observations, int64_t count);
  // act()'s values (head `head` of the count x heads `head_values`) and log-probabilities.
  void act_details(const float* head_values, int64_t count, std::span<const float> logp,
                   std::span<float> values, int64_t head, std::span<float> log_probs) const;
  // One gradient step on this rank's rows `index` of a minibatch of `count` rows over every
  // rank (the loss is the mean over all of them).
  LossStats train_minibatch(std::span<const int64_t> index, int64_t count);
  // The meta-gradient's passes before the update at the current parameters: grad J' . trace
  // (when there is a trace) and d/dgamma of the loss gradient into meta_d_gradient_.
  std::optional<double> meta_before_update(std::span<const float> meta_advantages, double gamma);

  PpoConfig config_;
  nn::NetworkConfig network_config_;
  std::vector<int64_t> obs_shape_;
  int64_t num_actions_ = 0;  // discrete: actions; continuous: the action's dimension D
  bool gaussian_ = false;    // a Box action space: a diagonal Gaussian policy
  std::vector<float> action_low_, action_high_;  // (D) where the environment's actions are clipped
  int64_t obs_size_;
  int64_t value_heads_;
  nn::ActorCritic network_{nullptr};  // the parameters (LibTorch tensors: checkpoints)
  std::unique_ptr<FastActorCritic> fast_;  // forward, loss gradient, clip and Adam over them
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
  // Continuous actions: the samples (unclipped, what the log-probabilities are of), per
  // rollout row (T N x D) and per step (N x D), and the clipped ones the environments get.
  std::vector<float> continuous_actions_, step_samples_, step_clipped_, mb_continuous_actions_;
  Normalizer normalizer_;  // ppo.normalize_observations / normalize_rewards
  double reward_gamma_ = 0.99;
  std::vector<float> act_obs_;  // act()'s observations, normalised
  // Clips step_samples_ into step_clipped_.
  void clip_actions(int64_t count, const float* samples, float* clipped) const;
  double learning_rate_ = 0.0;
  int64_t learning_head_ = 0;
  std::vector<float> meta_trace_, meta_d_gradient_;  // ppo/meta_gradient.hpp
  std::vector<float> meta_d_logits_, meta_d_values_, meta_d_adv_, meta_d_norm_, meta_d_log_std_;
  std::vector<double> meta_var_, meta_d_log_std_sum_;  // Gaussian: sigma_j^2, the log-std's sums
  // Minibatch gathered contiguously for the fast path.
  std::vector<float> mb_obs_, mb_log_probs_, mb_advantages_, mb_returns_, mb_values_;
  std::vector<int64_t> mb_actions_;
};

}  // namespace gammarl::ppo
