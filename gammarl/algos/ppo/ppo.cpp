#include "gammarl/nn/torch_io.hpp"
#include "gammarl/algos/ppo/ppo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <cmath>
#include <limits>
#include <numeric>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/algos/ppo/meta_gradient.hpp"
#include "gammarl/nn/categorical.hpp"
#include "gammarl/nn/gaussian.hpp"

namespace gammarl::ppo {

Ppo::Ppo(const PpoConfig& config, const nn::NetworkConfig& network, const Space& observation_space,
         const Space& action_space, int64_t value_heads, uint64_t seed, dist::Collective& ranks)
    : config_(config),
      network_config_(network),
      obs_shape_(observation_space.shape()),
      obs_size_(observation_space.size()),
      value_heads_(value_heads),
      rng_(seed ^ 0x9e3779b97f4a7c15ULL),
      ranks_(&ranks) {
  validate(config_);
  gaussian_ = !action_space.is_discrete();
  num_actions_ = gaussian_ ? action_space.size() : action_space.n();
  if (gaussian_) {
    action_low_.assign(action_space.low().begin(), action_space.low().end());
    action_high_.assign(action_space.high().begin(), action_space.high().end());
  }
  nn::validate(network);
  torch::manual_seed(seed);  // weight initialisation only; sampling uses rng_
  network_ = nn::ActorCritic(obs_shape_, num_actions_, value_heads, network, gaussian_);
  bind();
  steps_ = config_.rollout_steps;
  envs_ = config_.num_envs;
  shard_ = RolloutShard{steps_, envs_, ranks.rank(), ranks.size()};
  const size_t tn = static_cast<size_t>(steps_ * envs_);
  obs_.assign(tn * static_cast<size_t>(obs_size_), 0.0f);
  log_probs_.assign(tn, 0.0f);
  rewards_.assign(tn, 0.0f);
  values_.assign(tn * static_cast<size_t>(value_heads_), 0.0f);
  next_values_.assign(tn * static_cast<size_t>(value_heads_), 0.0f);
  actions_.assign(tn, 0);
  terminated_.assign(tn, 0);
  ended_.assign(tn, 0);
  truncated_.assign(tn, 0);
  advantages_.assign(tn * static_cast<size_t>(value_heads_), 0.0f);
  returns_.assign(tn * static_cast<size_t>(value_heads_), 0.0f);
  step_log_probs_.assign(static_cast<size_t>(envs_), 0.0f);
  step_actions_.assign(static_cast<size_t>(envs_), 0);
  normalizer_ = Normalizer(config_.normalize_observations, config_.normalize_rewards, obs_size_,
                           envs_, config_.clip_observations, config_.clip_rewards);
  if (gaussian_) {
    const auto D = static_cast<size_t>(num_actions_);
    continuous_actions_.assign(tn * D, 0.0f);
    step_samples_.assign(static_cast<size_t>(envs_) * D, 0.0f);
    step_clipped_.assign(static_cast<size_t>(envs_) * D, 0.0f);
  }
}

void Ppo::clip_actions(int64_t count, const float* samples, float* clipped) const {
  const int64_t D = num_actions_;
  for (int64_t i = 0; i < count; ++i)
    for (int64_t j = 0; j < D; ++j)
      clipped[i * D + j] = std::clamp(samples[i * D + j], action_low_[j], action_high_[j]);
}

void Ppo::bind() {
  fast_ = std::make_unique<FastActorCritic>(network_, obs_shape_, network_config_,
                                            config_.adam_eps);
  fast_->reduce_over(*ranks_);
}

uint64_t Ppo::checksum() const {
  StreamingChecksum hash;
  hash.update_value(fast_->checksum());
  hash.update_value(rng_.state());
  return hash.digest();
}

std::pair<const float*, const float*> Ppo::evaluate(const float* observations, int64_t count) {
  fast_->forward(observations, count);
  return {fast_->logits(), fast_->values()};
}

void Ppo::collect(VectorEnv& envs,
                  const std::function<void(const EpisodeRecord&, int64_t)>& on_episode) {
  if (envs.num_envs() != envs_)
    throw std::invalid_argument(
        fmt::format("ppo: {} environments, configured for {}", envs.num_envs(), envs_));
  torch::InferenceMode inference;
  const int64_t N = envs_, H = value_heads_, T = steps_;
  const size_t plane = static_cast<size_t>(T * N);
  const int64_t A = num_actions_;
  auto store_values = [&](const float* data, int64_t t) {
    for (int64_t i = 0; i < N; ++i)
      for (int64_t h = 0; h < H; ++h) values_[h * plane + t * N + i] = data[i * H + h];
  };
  std::vector<int64_t> truncated_rows;
  truncated_rows.reserve(static_cast<size_t>(N));
  truncated_index_.clear();
  truncated_finals_.clear();
  final_values_.assign(static_cast<size_t>(H), {});
  for (int64_t t = 0; t < T; ++t) {
    const std::span<const float> env_obs = envs.observations();
    const std::span<float> obs(obs_.data() + t * N * obs_size_, env_obs.size());
    std::copy(env_obs.begin(), env_obs.end(), obs.begin());
    normalizer_.observe_and_normalize(obs, N, *ranks_);  // in place, in the rollout
    const auto [logits, values] = evaluate(obs.data(), N);
    // The run's one stream samples every rank's environments in turn (ppo/data_parallel.hpp).
    const uint64_t per_env = gaussian_ ? nn::gaussian_draws_per_row(A) : 1;
    rng_.discard(per_env * static_cast<uint64_t>(shard_.env_offset()));
    if (gaussian_)
      nn::gaussian_sample(logits, fast_->log_std(), N, A, rng_, step_samples_.data(),
                          step_log_probs_.data());
    else
      nn::categorical_sample(logits, N, A, rng_, step_actions_, step_log_probs_);
    rng_.discard(per_env * static_cast<uint64_t>(shard_.global_envs() - shard_.env_offset() - N));
    store_values(values, t);
    std::copy(step_log_probs_.begin(), step_log_probs_.end(), log_probs_.begin() + t * N);
    if (gaussian_) {
      // The log-probability is of the unclipped sample; the environment gets it clipped to
      // its bounds (CleanRL's ppo_continuous_action, SB3).
      std::copy(step_samples_.begin(), step_samples_.end(), continuous_actions_.begin() + t * N * A);
      clip_actions(N, step_samples_.data(), step_clipped_.data());
      envs.step(std::span<const float>(step_clipped_));
    } else {
      std::copy(step_actions_.begin(), step_actions_.end(), actions_.begin() + t * N);
      envs.step(std::span<const int64_t>(step_actions_));
    }
    truncated_rows.clear();
    for (int64_t i = 0; i < N; ++i) {
      const int64_t k = t * N + i;
      rewards_[k] = envs.rewards()[i];
      terminated_[k] = envs.terminated()[i];
      truncated_[k] = envs.truncated()[i];
      ended_[k] = terminated_[k] || truncated_[k];
      if (truncated_[k]) truncated_rows.push_back(i);
    }
    // ppo.normalize_rewards: the rollout keeps the scaled rewards (what every critic learns).
    normalizer_.scale_rewards(std::span(rewards_).subspan(t * N, N),
                              std::span<const uint8_t>(ended_).subspan(t * N, N), reward_gamma_,
                              *ranks_);
    // A truncated episode is bootstrapped from its final observation (not the reset one).
    if (!truncated_rows.empty()) {
      std::vector<float> finals;
      finals.reserve(truncated_rows.size() * static_cast<size_t>(obs_size_));
      for (int64_t i : truncated_rows) {
        const auto row = envs.final_observations().subspan(i * obs_size_, obs_size_);
        finals.insert(finals.end(), row.begin(), row.end());
        truncated_index_.push_back(t * N + i);
      }
      normalizer_.normalize(finals);
      truncated_finals_.insert(truncated_finals_.end(), finals.begin(), finals.end());
      const auto count = static_cast<int64_t>(truncated_rows.size());
      const float* final_values = evaluate(finals.data(), count).second;
      for (int64_t r = 0; r < count; ++r)
        for (int64_t h = 0; h < H; ++h)
          final_values_[static_cast<size_t>(h)].push_back(final_values[r * H + h]);
    }
    for (const EpisodeRecord& record : envs.finished_episodes()) on_episode(record, t);
  }
  // Where the next rollout starts, valued; then V(s_{t+1}) of every step, per head.
  last_obs_.assign(envs.observations().begin(), envs.observations().end());
  normalizer_.normalize(last_obs_);  // its statistics are updated when its step is collected
  const float* last_values = evaluate(last_obs_.data(), N).second;
  last_values_.resize(static_cast<size_t>(H * N));
  for (int64_t i = 0; i < N; ++i)
    for (int64_t h = 0; h < H; ++h) last_values_[h * N + i] = last_values[i * H + h];
  const RolloutView view = rollout();
  for (int64_t h = 0; h < H; ++h)
    assemble_next_values(view,
                         {std::span<const float>(values_).subspan(h * plane, plane),
                          std::span<const float>(last_values_).subspan(h * N, N),
                          final_values_[static_cast<size_t>(h)]},
                         std::span(next_values_).subspan(h * plane, plane));
}

UpdateMetrics Ppo::update(const std::vector<double>& gammas, double learning_rate,
                          int64_t learning_head, std::span<const float> meta_advantages) {
  if (static_cast<int64_t>(gammas.size()) != value_heads_)
    throw std::invalid_argument(
        fmt::format("ppo: {} discounts for {} value heads", gammas.size(), value_heads_));
  if (learning_head < 0 || learning_head >= value_heads_)
    throw std::invalid_argument(fmt::format("ppo: no value head {}", learning_head));
  learning_head_ = learning_head;
  // B: this rank's rows; BG: the whole rollout's over every rank (the same in one process).
  const int64_t B = steps_ * envs_, BG = shard_.global_rows();
  dist::Collective& ranks = *ranks_;
  UpdateMetrics metrics;
  metrics.measurement = measure_advantages(rollout(), values_, next_values_, gammas,
                                           config_.gae_lambda, advantages_, returns_, ranks);
  learning_rate_ = learning_rate;
  const bool meta = !meta_advantages.empty();
  if (meta) metrics.measurement.meta_gradient = meta_before_update(meta_advantages, gammas[0]);

  // Every rank draws the same order over the whole rollout and trains on its rows of each
  // minibatch (ppo/data_parallel.hpp).
  const int64_t minibatch = BG / config_.minibatches;
  std::vector<int64_t> order(static_cast<size_t>(BG));
  std::iota(order.begin(), order.end(), 0);
  int64_t minibatches_run = 0;
  for (int64_t epoch = 0; epoch < config_.epochs; ++epoch) {
    for (int64_t i = BG - 1; i > 0; --i)
      std::swap(order[i], order[rng_.uniform_int(static_cast<uint32_t>(i + 1))]);
    double epoch_kl = 0.0;
    for (int64_t m = 0; m < config_.minibatches; ++m) {
      const auto global = std::span<const int64_t>(order).subspan(m * minibatch, minibatch);
      shard_.local_rows(global, local_index_);
      LossStats s = train_minibatch(local_index_, minibatch);
      if (!ranks.solo()) {  // each rank's are its rows' share of the minibatch means
        std::array<double, 5> terms = s.terms();
        ranks.sum(std::span<double>(terms));
        s = LossStats::of(terms);
      }
      metrics.loss += s;
      epoch_kl += s.approx_kl;
      ++minibatches_run;
    }
    metrics.epochs = epoch + 1;
    if (config_.target_kl > 0 &&
        epoch_kl / static_cast<double>(config_.minibatches) > config_.target_kl)
      break;
  }
  const double n = static_cast<double>(minibatches_run);
  metrics.loss /= n;
  if (meta) {  // z = -lr S P (.) d/dgamma grad L, P after the update (ppo/meta_gradient.hpp)
    meta_trace_.resize(meta_d_gradient_.size());
    fast_->preconditioner(meta_trace_);
    const double scale = -learning_rate * n;
    for (size_t k = 0; k < meta_trace_.size(); ++k)
      meta_trace_[k] = static_cast<float>(scale * meta_trace_[k] * meta_d_gradient_[k]);
  }
  // Explained variance of the learning head: 1 - Var(R - V) / Var(R), on the whole rollout.
  const float* returns = returns_.data() + learning_head * B;
  const float* values = values_.data() + learning_head * B;
  std::array<double, 2> means{0, 0}, vars{0, 0};
  for (int64_t k = 0; k < B; ++k) {
    means[0] += returns[k];
    means[1] += returns[k] - values[k];
  }
  if (!ranks.solo()) ranks.sum(std::span<double>(means));
  const double mean_r = means[0] / BG, mean_d = means[1] / BG;
  for (int64_t k = 0; k < B; ++k) {
    vars[0] += (returns[k] - mean_r) * (returns[k] - mean_r);
    const double d = returns[k] - values[k] - mean_d;
    vars[1] += d * d;
  }
  if (!ranks.solo()) ranks.sum(std::span<double>(vars));
  const double var_r = vars[0], var_d = vars[1];
  metrics.explained_variance = var_r > 0 ? 1.0 - var_d / var_r : 0.0;
  return metrics;
}

std::optional<double> Ppo::meta_before_update(std::span<const float> meta_advantages,
                                              double gamma) {
  const int64_t B = steps_ * envs_, A = num_actions_, H = value_heads_;
  if (H != 1 || !ranks_->solo())
    throw UsageError("the meta-gradient discount trains PPO with one value head, in one process");
  if (static_cast<int64_t>(meta_advantages.size()) != B)
    throw std::invalid_argument("ppo: one reference advantage per rollout row");
  const double inv_b = 1.0 / static_cast<double>(B);
  meta_d_logits_.resize(static_cast<size_t>(B * A));
  meta_d_values_.assign(static_cast<size_t>(B * H), 0.0f);
  // The gradient of c * mean_i[w_i log pi(a_i|s_i)] with respect to the policy head's
  // outputs: categorical, c w_i (onehot(a_i) - p_i) / B; Gaussian (a_i the unclipped sample),
  // c w_i (a_ij - mu_ij) / sigma_j^2 / B for the means and
  // sum_i c w_i ((a_ij - mu_ij)^2 / sigma_j^2 - 1) / B for log sigma_j.
  auto policy_gradient_logits = [&](std::span<const float> w, double c) {
    const float* logits = fast_->logits();
    if (gaussian_) {
      const float* log_std = fast_->log_std();
      meta_var_.resize(static_cast<size_t>(A));
      meta_d_log_std_sum_.assign(static_cast<size_t>(A), 0.0);
      for (int64_t j = 0; j < A; ++j) meta_var_[j] = std::exp(2.0 * static_cast<double>(log_std[j]));
      for (int64_t i = 0; i < B; ++i)
        for (int64_t j = 0; j < A; ++j) {
          const double var = meta_var_[j];
          const double diff = static_cast<double>(continuous_actions_[i * A + j]) - logits[i * A + j];
          meta_d_logits_[i * A + j] = static_cast<float>(c * w[i] * diff / var * inv_b);
          meta_d_log_std_sum_[j] += c * w[i] * (diff * diff / var - 1.0) * inv_b;
        }
      meta_d_log_std_.assign(meta_d_log_std_sum_.begin(), meta_d_log_std_sum_.end());
      return;
    }
    for (int64_t i = 0; i < B; ++i) {
      const float* l = logits + i * A;
      const double top = *std::max_element(l, l + A);
      double sum = 0;
      for (int64_t j = 0; j < A; ++j) sum += std::exp(l[j] - top);
      for (int64_t j = 0; j < A; ++j) {
        const double p = std::exp(l[j] - top) / sum;
        meta_d_logits_[i * A + j] =
            static_cast<float>(c * w[i] * ((j == actions_[i] ? 1.0 : 0.0) - p) * inv_b);
      }
    }
  };
  std::optional<double> meta_gradient;
  fast_->forward(obs_.data(), B);
  if (!meta_trace_.empty()) {  // grad J'(theta_k) . z_{k-1}
    policy_gradient_logits(meta_advantages, 1.0);
    const std::span<const float> g =
        fast_->gradient(obs_.data(), meta_d_logits_.data(), meta_d_values_.data(), B,
                        gaussian_ ? meta_d_log_std_.data() : nullptr);
    double dot = 0;
    for (size_t k = 0; k < g.size(); ++k) dot += static_cast<double>(g[k]) * meta_trace_[k];
    meta_gradient = dot;
  }
  // d/dgamma grad L = -mean[dAhat grad log pi] - c_v mean[dR grad V].
  const RolloutView r = rollout();
  const auto plane = static_cast<size_t>(B);
  const GaeInput input{steps_,
                       envs_,
                       r.rewards,
                       std::span<const float>(values_).subspan(0, plane),
                       std::span<const float>(next_values_).subspan(0, plane),
                       r.terminated,
                       r.ended};
  meta_d_adv_.resize(plane);
  gae_gamma_derivative(input, gamma, config_.gae_lambda,
                       std::span<const float>(advantages_).subspan(0, plane), meta_d_adv_);
  std::span<const float> d_adv = meta_d_adv_;
  if (config_.normalize_advantages) {
    meta_d_norm_.resize(plane);
    normalized_derivative(std::span<const float>(advantages_).subspan(0, plane), meta_d_adv_,
                          meta_d_norm_);
    d_adv = meta_d_norm_;
  }
  fast_->forward(obs_.data(), B);
  policy_gradient_logits(d_adv, -1.0);
  for (int64_t i = 0; i < B; ++i)
    meta_d_values_[i] = static_cast<float>(-config_.value_coef * meta_d_adv_[i] * inv_b);
  const std::span<const float> q =
      fast_->gradient(obs_.data(), meta_d_logits_.data(), meta_d_values_.data(), B,
                      gaussian_ ? meta_d_log_std_.data() : nullptr);
  meta_d_gradient_.assign(q.begin(), q.end());
  return meta_gradient;
}

LossStats Ppo::train_minibatch(std::span<const int64_t> index, int64_t count) {
  const int64_t M = static_cast<int64_t>(index.size()), H = value_heads_, B = steps_ * envs_;
  mb_obs_.resize(static_cast<size_t>(M * obs_size_));
  mb_actions_.resize(static_cast<size_t>(M));
  const int64_t D = num_actions_;
  if (gaussian_) mb_continuous_actions_.resize(static_cast<size_t>(M * D));
  mb_log_probs_.resize(static_cast<size_t>(M));
  mb_advantages_.resize(static_cast<size_t>(M));
  mb_returns_.resize(static_cast<size_t>(M * H));
  mb_values_.resize(static_cast<size_t>(M * H));
  for (int64_t r = 0; r < M; ++r) {
    const int64_t k = index[r];
    std::copy_n(obs_.begin() + k * obs_size_, obs_size_, mb_obs_.begin() + r * obs_size_);
    mb_actions_[r] = actions_[k];
    if (gaussian_)
      std::copy_n(continuous_actions_.begin() + k * D, D, mb_continuous_actions_.begin() + r * D);
    mb_log_probs_[r] = log_probs_[k];
    mb_advantages_[r] = advantages_[learning_head_ * B + k];
    for (int64_t h = 0; h < H; ++h) {
      mb_returns_[r * H + h] = returns_[h * B + k];
      mb_values_[r * H + h] = values_[h * B + k];
    }
  }
  if (config_.normalize_advantages)  // as LibTorch's (a - mean) / (std + 1e-8), std unbiased
    normalize_advantages(mb_advantages_, count, *ranks_);
  MinibatchArrays batch{mb_actions_.data(),    mb_log_probs_.data(), mb_advantages_.data(),
                        mb_returns_.data(),    mb_values_.data(),    M,
                        count};
  if (gaussian_) batch.continuous_actions = mb_continuous_actions_.data();
  return fast_->ppo_step(mb_obs_.data(), batch, config_, learning_rate_);
}

RolloutView Ppo::rollout() const {
  return {steps_,       envs_,        obs_,           rewards_, terminated_,
          ended_,       truncated_index_, truncated_finals_, last_obs_};
}

void Ppo::act(std::span<const float> observations, int64_t count, bool greedy,
              std::span<float> actions, std::span<float> values, int64_t head,
              std::span<float> log_probs) {
  if (!gaussian_) throw std::logic_error("ppo: continuous actions asked of a discrete policy");
  torch::InferenceMode inference;
  act_obs_.assign(observations.begin(), observations.begin() + count * obs_size_);
  normalizer_.normalize(act_obs_);
  const auto [means, head_values] = evaluate(act_obs_.data(), count);
  std::vector<float> samples(static_cast<size_t>(count * num_actions_)), logp(static_cast<size_t>(count));
  nn::gaussian_sample(means, fast_->log_std(), count, num_actions_, rng_, samples.data(),
                      logp.data(), greedy);
  clip_actions(count, samples.data(), actions.data());
  act_details(head_values, count, logp, values, head, log_probs);
}

void Ppo::act(std::span<const float> observations, int64_t count, bool greedy,
              std::span<int64_t> actions, std::span<float> values, int64_t head,
              std::span<float> log_probs) {
  if (gaussian_) throw std::logic_error("ppo: discrete actions asked of a Gaussian policy");
  torch::InferenceMode inference;
  act_obs_.assign(observations.begin(), observations.begin() + count * obs_size_);
  normalizer_.normalize(act_obs_);
  const auto [logits, head_values] = evaluate(act_obs_.data(), count);
  std::vector<float> logp(static_cast<size_t>(count));
  nn::categorical_sample(logits, count, num_actions_, rng_, actions, logp, greedy);
  act_details(head_values, count, logp, values, head, log_probs);
}

void Ppo::act_details(const float* head_values, int64_t count, std::span<const float> logp,
                      std::span<float> values, int64_t head, std::span<float> log_probs) const {
  if (head < 0 || head >= value_heads_)
    throw std::invalid_argument(fmt::format("ppo: value head {} of {}", head, value_heads_));
  for (int64_t b = 0; b < static_cast<int64_t>(values.size()) && b < count; ++b)
    values[static_cast<size_t>(b)] = head_values[b * value_heads_ + head];
  std::copy_n(logp.begin(), std::min(log_probs.size(), logp.size()), log_probs.begin());
}

void Ppo::save(const std::string& dir) {
  nn::save_torch(network_, dir + "/model.pt");
  if (normalizer_.observations() || normalizer_.rewards()) {
    std::vector<double> state = normalizer_.state();
    nn::save_torch(std::vector<torch::Tensor>{torch::from_blob(
                       state.data(), {static_cast<int64_t>(state.size())}, torch::kFloat64)},
                   dir + "/normalization.pt");
  }
  fast_->save_optimizer(dir + "/optimizer_fast.pt");
  if (!meta_trace_.empty())
    nn::save_torch(std::vector<torch::Tensor>{torch::from_blob(
                       meta_trace_.data(), {static_cast<int64_t>(meta_trace_.size())},
                       torch::kFloat32)},
                   dir + "/meta_trace.pt");
}

void Ppo::load(const std::string& dir) {
  if (!std::filesystem::exists(dir + "/optimizer_fast.pt") &&
      std::filesystem::exists(dir + "/optimizer.pt"))
    throw UsageError(fmt::format(
        "checkpoint '{}' was written by PPO's LibTorch training path (a run begun with "
        "network.fast_mlp or fast_cnn = false, or before its network had the fast path), which "
        "was removed: gammarl built from git b80bb05 or earlier resumes it",
        dir));
  nn::load_torch(network_, dir + "/model.pt");
  bind();  // loading points the parameter tensors at new storage: bind them again
  if (normalizer_.observations() || normalizer_.rewards()) {
    if (!std::filesystem::exists(dir + "/normalization.pt"))
      throw UsageError(fmt::format(
          "checkpoint '{}' has no normalization.pt: it was written without ppo.normalize_"
          "observations / normalize_rewards, which its config now asks for",
          dir));
    std::vector<torch::Tensor> state;
    nn::load_torch(state, dir + "/normalization.pt");
    if (state.size() != 1) throw std::runtime_error(fmt::format("'{}/normalization.pt' is damaged", dir));
    const torch::Tensor t = state[0].to(torch::kFloat64).contiguous();
    normalizer_.set_state(std::span<const double>(t.data_ptr<double>(), static_cast<size_t>(t.numel())));
  }
  fast_->load_optimizer(dir + "/optimizer_fast.pt");
  meta_trace_.clear();
  if (std::filesystem::exists(dir + "/meta_trace.pt")) {
    std::vector<torch::Tensor> trace;
    nn::load_torch(trace, dir + "/meta_trace.pt");
    if (trace.size() != 1 || trace[0].numel() != fast_->parameter_count())
      throw std::runtime_error(fmt::format("'{}/meta_trace.pt' does not match this network", dir));
    const torch::Tensor t = trace[0].contiguous();
    meta_trace_.assign(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
}

}  // namespace gammarl::ppo
