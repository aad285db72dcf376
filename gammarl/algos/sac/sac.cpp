#include "gammarl/algos/sac/sac.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "gammarl/algos/sac/critic_input.hpp"
#include "gammarl/algos/sac/targets.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"

namespace gammarl::sac {
namespace fs = std::filesystem;
namespace {

// tanh(u) and log(1 - tanh(u)^2) from one expm1 and one log (the two were tanh, exp and log1p:
// a tenth of a small network's SAC step). With m = expm1(-2|u|) in (-1, 0]:
// tanh|u| = -m / (2 + m), and log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)) with
// softplus(-2u) = max(-2u, 0) + log(2 + m). Both stay accurate for small and large |u|.
struct Squash {
  double action, log_det;  // tanh(u), log(1 - tanh(u)^2)
};
Squash squash(double u) {
  const double m = std::expm1(-2.0 * std::abs(u));
  const double magnitude = -m / (2.0 + m);
  const double softplus = std::max(-2.0 * u, 0.0) + std::log(2.0 + m);
  return {u < 0 ? -magnitude : magnitude, 2.0 * (std::numbers::ln2 - u - softplus)};
}

nn::Activation activation_of(const SacConfig& c) {
  return c.relu ? nn::Activation::relu : nn::Activation::tanh;
}

constexpr uint32_t kFormat = 1;  // sac.bin layout version

}  // namespace

void Batch::resize(int64_t batch, int64_t obs_size, int64_t action_size) {
  size = batch;
  const auto b = static_cast<size_t>(batch);
  observations.resize(b * static_cast<size_t>(obs_size));
  next_observations.resize(b * static_cast<size_t>(obs_size));
  actions.resize(b * static_cast<size_t>(action_size));
  rewards.resize(b);
  terminated.resize(b);
}

namespace {
int64_t checked_action_size(const Space& action_space) {
  if (action_space.is_discrete())
    throw UsageError(fmt::format(
        "SAC needs a continuous (Box) action space; this environment's is {}: use run.algo = "
        "\"ppo\"",
        action_space.to_string()));
  for (int64_t i = 0; i < action_space.size(); ++i)
    if (!std::isfinite(action_space.low()[i]) || !std::isfinite(action_space.high()[i]))
      throw UsageError(fmt::format("SAC needs finite action bounds; the action space is {}",
                                   action_space.to_string()));
  return action_space.size();
}
}  // namespace

Sac::Sac(const SacConfig& config, const Space& observation_space, const Space& action_space,
         int64_t heads, uint64_t seed, int64_t probes, const std::optional<GoalSpec>& goal)
    : config_((validate(config), config)),
      obs_size_(observation_space.size()),
      action_size_(checked_action_size(action_space)),
      heads_(heads),
      action_low_(action_space.low().begin(), action_space.low().end()),
      action_high_(action_space.high().begin(), action_space.high().end()),
      actor_([&] {
        Rng init(seed);
        return nn::Mlp(obs_size_, config.hidden, 2 * action_size_, activation_of(config), init);
      }()),
      actor_adam_(static_cast<int64_t>(actor_.parameters().size())),
      critic_([&] {
        Rng init(seed ^ 0x5ac0c217u);  // critics drawn from their own stream
        return TwinQ(obs_size_ + action_size_, config.hidden, std::max<int64_t>(heads, 1),
                     activation_of(config), init);
      }()),
      target_entropy_(config.target_entropy_per_dim * static_cast<double>(action_size_)),
      buffer_(config.buffer_size, obs_size_, action_size_),
      rng_(seed) {
  if (heads < 1) throw std::invalid_argument("Sac: needs at least one critic head");
  log_alpha_[0] = static_cast<float>(std::log(config.init_alpha));
  if (probes > 0)
    probes_ = std::make_unique<SoftQProbes>(obs_size_, action_size_, config_, probes, seed);
  if (config_.her) {
    if (!goal)
      throw UsageError(
          "sac.her = true needs a goal-conditioned environment (one with a goal_spec, e.g. "
          "reach-episodic or reach-continuing)");
    hindsight_ = std::make_unique<Hindsight>(*goal, config_.her_k,
                                             parse_her_strategy(config_.her_strategy),
                                             config_.buffer_size, config_.num_envs);
  }
}

PolicySamples Sac::last_samples() const {
  return {next_action_keep_, next_log_prob_keep_, pi_action_keep_, pi_log_prob_keep_,
          last_alpha_};
}

double Sac::alpha() const { return std::exp(static_cast<double>(log_alpha_[0])); }

void Sac::sample_actions(const float* observations, int64_t batch, const float* noise) {
  const int64_t D = action_size_;
  actor_.forward(observations, batch);
  const float* out = actor_.output();  // (B x 2D): means, then log standard deviations
  const auto n = static_cast<size_t>(batch * D);
  action_.resize(n);
  pre_tanh_.resize(n);
  std_.resize(n);
  clamped_.resize(n);
  log_prob_.resize(static_cast<size_t>(batch));
  const double half_log_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
  for (int64_t b = 0; b < batch; ++b) {
    double log_prob = 0.0;
    for (int64_t i = 0; i < D; ++i) {
      const size_t k = static_cast<size_t>(b * D + i);
      const double mean = out[b * 2 * D + i];
      const double raw = out[b * 2 * D + D + i];
      const double log_std = std::clamp(raw, config_.log_std_min, config_.log_std_max);
      const double std = std::exp(log_std);
      const double eps = noise[k];
      const double u = mean + std * eps;
      const Squash squashed = squash(u);
      const double a = squashed.action;
      log_prob += -0.5 * eps * eps - log_std - half_log_2pi - squashed.log_det;  // log N - log det
      action_[k] = static_cast<float>(a);
      pre_tanh_[k] = static_cast<float>(u);
      std_[k] = static_cast<float>(std);
      clamped_[k] = (raw < config_.log_std_min || raw > config_.log_std_max) ? 1.0f : 0.0f;
    }
    log_prob_[static_cast<size_t>(b)] = static_cast<float>(log_prob);
  }
}

void Sac::join(const float* observations, const float* actions, int64_t batch) {
  critic_input(observations, obs_size_, actions, action_size_, batch, joined_);
}

void Sac::actor_backward(TwinQ& critic, int64_t L, const float* observations, int64_t B,
                         std::span<const float> noise, double alpha, StepStats* stats) {
  const int64_t D = action_size_, H = critic.heads();
  const auto bh = static_cast<size_t>(B * H);
  const double inv_b = 1.0 / static_cast<double>(B);
  join(observations, action_.data(), B);
  q_pi_.resize(2 * bh);
  d_q_.resize(bh);
  for (int j = 0; j < 2; ++j) {
    critic.critic(j).forward(joined_.data(), B);
    std::copy_n(critic.critic(j).output(), bh, q_pi_.data() + j * bh);
  }
  min_q_.resize(bh);
  for (size_t k = 0; k < bh; ++k) min_q_[k] = std::min(q_pi_[k], q_pi_[bh + k]);
  // dL/da through the smaller twin (ties: critic 1); only the learning head enters the loss.
  std::vector<float>& d_action = d_joined_;  // (B x D) per critic, summed into g below
  std::vector<double>& g = d_action_sum_;
  g.assign(static_cast<size_t>(B * D), 0.0);
  d_action.resize(static_cast<size_t>(B * D));
  for (int j = 0; j < 2; ++j) {
    std::fill(d_q_.begin(), d_q_.end(), 0.0f);
    bool any = false;
    for (int64_t b = 0; b < B; ++b) {
      const size_t k = static_cast<size_t>(b * H + L);
      const bool smaller = j == 0 ? q_pi_[k] <= q_pi_[bh + k] : q_pi_[bh + k] < q_pi_[k];
      if (smaller) {
        d_q_[k] = static_cast<float>(-inv_b);
        any = true;
      }
    }
    if (!any) continue;
    critic.critic(j).backward(joined_.data(), d_q_.data(), B, false, d_action.data(), obs_size_);
    for (size_t k = 0; k < g.size(); ++k) g[k] += d_action[k];
  }
  d_actor_.resize(static_cast<size_t>(B * 2 * D));
  for (int64_t b = 0; b < B; ++b) {
    const double log_prob = log_prob_[static_cast<size_t>(b)];
    if (stats) {
      stats->actor_loss += (alpha * log_prob - min_q_[static_cast<size_t>(b * H + L)]) * inv_b;
      stats->entropy -= log_prob * inv_b;
    }
    for (int64_t i = 0; i < D; ++i) {
      const size_t k = static_cast<size_t>(b * D + i);
      const double a = action_[k];
      const double std = std_[k];
      const double eps = noise[k];
      // d log pi / du = 2 tanh(u); d a / du = 1 - a^2; u = mean + std eps.
      const double d_u = alpha * 2.0 * a * inv_b + g[k] * (1.0 - a * a);
      d_actor_[static_cast<size_t>(b * 2 * D + i)] = static_cast<float>(d_u);
      // d log pi / d log_std = -1 + (d log pi / du) std eps; zero where log_std was clamped.
      d_actor_[static_cast<size_t>(b * 2 * D + D + i)] =
          clamped_[k] != 0.0f ? 0.0f : static_cast<float>(d_u * std * eps - alpha * inv_b);
    }
  }
  actor_.backward(observations, d_actor_.data(), B, true);
}

void Sac::sample_batch() {
  const int64_t B = config_.batch_size, D = action_size_;
  batch_.resize(B, obs_size_, D);
  sampled_rows_.resize(hindsight_ ? static_cast<size_t>(B) : 0);
  buffer_.sample(B, rng_, batch_.observations, batch_.actions, batch_.rewards,
                 batch_.next_observations, batch_.terminated, sampled_rows_);
  if (hindsight_)
    hindsight_->relabel(buffer_, {sampled_rows_, batch_.observations, batch_.next_observations,
                                  batch_.rewards, batch_.terminated},
                        rng_);
}

StepStats Sac::gradient_step(const Batch& batch, std::span<const float> noise_next,
                             std::span<const float> noise_pi, const std::vector<double>& gammas,
                             double learning_rate, bool meta) {
  const int64_t B = batch.size, D = action_size_, H = heads_;
  if (static_cast<int64_t>(gammas.size()) != H)
    throw std::invalid_argument("Sac::gradient_step: one discount per critic head");
  if (static_cast<int64_t>(noise_next.size()) != B * D ||
      static_cast<int64_t>(noise_pi.size()) != B * D)
    throw std::invalid_argument("Sac::gradient_step: noise must be batch x action_size");
  const double alpha = this->alpha();  // the temperature before this step's update (as SB3)
  const double inv_b = 1.0 / static_cast<double>(B);
  StepStats stats;
  stats.alpha = alpha;

  // 1. Soft TD targets from the target critics at (s', a'), a' ~ pi(.|s').
  sample_actions(batch.next_observations.data(), B, noise_next.data());
  last_alpha_ = alpha;
  if (probes_) {  // the probe critics reuse these draws
    next_action_keep_.assign(action_.begin(), action_.end());
    next_log_prob_keep_.assign(log_prob_.begin(), log_prob_.end());
  }
  join(batch.next_observations.data(), action_.data(), B);
  critic_.td_targets(joined_.data(), B, batch.rewards, batch.terminated, log_prob_, alpha, gammas,
                     targets_y_);
  if (meta) meta_td_derivative(batch, alpha);

  // 2. a_pi ~ pi(.|s). The actor does not change before its own update in step 4, so this is
  // also the draw its loss uses; drawn here so that V(s) for A(gamma) can be read from the
  // critics before their update, the network state Q(s, a) is read from in step 3 (issue 34:
  // Q before and V after the update gave A a bias of the size of one step's change).
  sample_actions(batch.observations.data(), B, noise_pi.data());
  if (probes_) {
    pi_action_keep_.assign(action_.begin(), action_.end());
    pi_log_prob_keep_.assign(log_prob_.begin(), log_prob_.end());
  }
  if (measure_advantage_) {
    join(batch.observations.data(), action_.data(), B);
    critic_.min_q(joined_.data(), B, v_before_);
  }

  // 3. Critics: loss 0.5 sum_j sum_h mean_b (Q_j,h(s, a) - y_h)^2, one Adam step each.
  join(batch.observations.data(), batch.actions.data(), B);
  if (meta) meta_critic_directions(B);
  TwinQ::FitSums sums;
  critic_.fit(joined_.data(), B, targets_y_, learning_rate, sums, true, min_q_taken_);
  if (meta) meta_critic_traces(learning_rate);
  stats.critic_loss = sums.loss;
  const int64_t L = learning_head_;  // the head the actor maximises
  for (int64_t b = 0; b < B; ++b)
    stats.q_mean += min_q_taken_[static_cast<size_t>(b * H + L)] * inv_b;

  // 4. Actor: loss mean_b (alpha log pi(a_pi|s) - min_j Q_j,0(s, a_pi)), a_pi reparameterised
  // (step 2's draw: action_, log_prob_ and the actor's activations still hold it), through the
  // critics just updated (as SB3).
  actor_backward(critic_, L, batch.observations.data(), B, noise_pi, alpha, &stats);
  if (meta) meta_actor_direction(batch.observations.data(), B, noise_pi);
  actor_adam_.step(actor_.parameters(), actor_.gradients(), learning_rate);

  if (meta) meta_actor_trace(learning_rate);

  // 5. Temperature: loss -mean(log_alpha (log pi + target_entropy)).
  if (config_.auto_alpha) {
    double mean_log_prob = 0;
    for (float lp : log_prob_) mean_log_prob += lp * inv_b;
    log_alpha_grad_[0] = static_cast<float>(-(mean_log_prob + target_entropy_));
    alpha_adam_.step(log_alpha_, log_alpha_grad_, learning_rate);
  }

  // 6. A(gamma_h) for the controller, Q(s, a) and V(s) both from the critics before this
  // step's update (steps 2 and 3).
  const double td_error_sq = sums.td_error_sq;
  if (measure_advantage_)
    stats.measurement =
        soft_advantage_measurement(min_q_taken_, v_before_, log_prob_, alpha, gammas);
  else
    stats.measurement.gammas = gammas;
  stats.measurement.td_error_sq = td_error_sq;

  // 7. Polyak averaging of the targets.
  critic_.polyak(config_.tau);
  return stats;
}

StepStats Sac::gradient_step(const std::vector<double>& gammas, double learning_rate,
                             bool meta) {
  const int64_t B = config_.batch_size, D = action_size_;
  sample_batch();
  noise_a_.resize(static_cast<size_t>(B * D));
  noise_b_.resize(static_cast<size_t>(B * D));
  for (float& x : noise_a_) x = static_cast<float>(rng_.normal());
  for (float& x : noise_b_) x = static_cast<float>(rng_.normal());
  return gradient_step(batch_, noise_a_, noise_b_, gammas, learning_rate, meta);
}

void Sac::act(const float* observations, int64_t count, bool greedy, float* squashed) {
  const int64_t D = action_size_;
  if (greedy) {
    actor_.forward(observations, count);
    for (int64_t b = 0; b < count; ++b)
      for (int64_t i = 0; i < D; ++i)
        squashed[b * D + i] = std::tanh(actor_.output()[b * 2 * D + i]);
    return;
  }
  noise_a_.resize(static_cast<size_t>(count * D));
  for (float& x : noise_a_) x = static_cast<float>(rng_.normal());
  sample_actions(observations, count, noise_a_.data());
  std::copy_n(action_.data(), count * D, squashed);
}

void Sac::to_env_actions(std::span<const float> squashed, std::span<float> env_actions) const {
  const auto D = static_cast<size_t>(action_size_);
  for (size_t k = 0; k < squashed.size(); ++k) {
    const size_t i = k % D;
    const float a = std::clamp(squashed[k], -1.0f, 1.0f);
    env_actions[k] = action_low_[i] + 0.5f * (a + 1.0f) * (action_high_[i] - action_low_[i]);
  }
}

IterationStats Sac::run(VectorEnv& envs, int64_t vector_steps, const std::vector<double>& gammas,
                        double learning_rate,
                        const std::function<void(const EpisodeRecord&, int64_t)>& on_episode,
                        const std::vector<double>& probe_gammas, int64_t learning_head,
                        bool meta) {
  if (meta && (probe_gammas.size() != 1 || heads_ != 1))
    throw std::invalid_argument(
        "Sac::run: the meta-gradient needs one critic head and one reference critic");
  if (learning_head < 0 || learning_head >= heads_)
    throw std::invalid_argument(fmt::format("Sac::run: no critic head {}", learning_head));
  learning_head_ = learning_head;
  const int64_t N = envs.num_envs(), D = action_size_, O = obs_size_;
  if (!probe_gammas.empty() && (!probes_ || probes_->count() != static_cast<int64_t>(probe_gammas.size())))
    throw std::invalid_argument("Sac::run: probe discounts without matching probe critics");

  obs_copy_.resize(static_cast<size_t>(N * O));
  next_obs_.resize(static_cast<size_t>(N * O));
  squashed_.resize(static_cast<size_t>(N * D));
  env_actions_.resize(static_cast<size_t>(N * D));
  IterationStats result;
  result.mean.measurement.gammas = gammas;
  if (measure_advantage_)
    result.mean.measurement.advantage.assign(static_cast<size_t>(heads_), 0.0);
  discount::Measurement& probe = result.probe_measurement;
  probe.gammas = probe_gammas;
  probe.advantage.assign(probe_gammas.size(), 0.0);
  for (int64_t t = 0; t < vector_steps; ++t) {
    const auto observations = envs.observations();
    std::copy(observations.begin(), observations.end(), obs_copy_.begin());
    if (env_steps_ < config_.learning_starts) {
      for (float& a : squashed_) a = static_cast<float>(rng_.uniform(-1.0, 1.0));
    } else {
      act(obs_copy_.data(), N, false, squashed_.data());
    }
    to_env_actions(squashed_, env_actions_);
    envs.step(std::span<const float>(env_actions_));
    // s' of an episode that ended is its final observation (the env has already reset).
    const auto next = envs.observations();
    const auto final_obs = envs.final_observations();
    for (int64_t i = 0; i < N; ++i) {
      const bool done =
          envs.terminated()[static_cast<size_t>(i)] || envs.truncated()[static_cast<size_t>(i)];
      const auto& source = done ? final_obs : next;
      std::copy_n(source.begin() + i * O, O, next_obs_.begin() + i * O);
    }
    buffer_.add(obs_copy_, squashed_, envs.rewards(), next_obs_, envs.terminated());
    if (hindsight_) {
      ended_.resize(static_cast<size_t>(N));
      for (int64_t i = 0; i < N; ++i)
        ended_[static_cast<size_t>(i)] =
            envs.terminated()[static_cast<size_t>(i)] || envs.truncated()[static_cast<size_t>(i)];
      hindsight_->record(obs_copy_, next_obs_, ended_, envs.failures());
    }
    env_steps_ += N;
    ++vector_steps_;
    for (const EpisodeRecord& e : envs.finished_episodes()) on_episode(e, t);
    if (env_steps_ > config_.learning_starts && vector_steps_ % config_.train_freq == 0) {
      for (int64_t g = 0; g < config_.gradient_steps; ++g) {
        // The iteration's first gradient step is its meta step (algos/sac/meta_gradient.hpp).
        const bool meta_step = meta && result.gradient_steps == 0;
        result.mean += gradient_step(gammas, learning_rate, meta_step);
        ++result.gradient_steps;
        if (!probe_gammas.empty()) {
          const ProbeStepStats p = probes_->step(batch_, last_samples(), probe_gammas,
                                                 learning_rate);
          probe += p.measurement;
          result.probe_critic_loss += p.critic_loss;
          ++result.probe_steps;
        }
        if (meta_step) {  // J' on a batch of its own, through the reference critic just trained
          sample_batch();
          noise_a_.resize(static_cast<size_t>(config_.batch_size * D));
          for (float& x : noise_a_) x = static_cast<float>(rng_.normal());
          result.meta_gradient = meta_gradient(batch_, noise_a_, probes_->probe(0), alpha());
        }
      }
    }
  }
  if (result.gradient_steps > 0) result.mean /= static_cast<double>(result.gradient_steps);
  if (result.probe_steps > 0) {
    probe.average_over(static_cast<double>(result.probe_steps));
    result.probe_critic_loss /= static_cast<double>(result.probe_steps);
  }
  return result;
}

void Sac::save(const std::string& dir) const {
  StateWriter out;
  out.write(kFormat);
  auto write_span = [&](std::span<const float> values) {
    out.write_vector(std::vector<float>(values.begin(), values.end()));
  };
  write_span(actor_.parameters());
  for (int j = 0; j < 2; ++j) write_span(critic_.critic(j).parameters());
  for (int j = 0; j < 2; ++j) write_span(critic_.target(j).parameters());
  actor_adam_.save_state(out);
  for (int j = 0; j < 2; ++j) critic_.adam(j).save_state(out);
  out.write(log_alpha_[0]);
  alpha_adam_.save_state(out);
  out.write(env_steps_);
  out.write(vector_steps_);
  write_file_atomically(fs::path(dir) / "sac.bin", out.data());
  if (probes_) {
    StateWriter probes;
    probes_->save_state(probes);
    write_file_atomically(fs::path(dir) / "probes.bin", probes.data());
  }
  if (config_.save_replay) {
    StateWriter replay;
    buffer_.save_state(replay);
    if (hindsight_) hindsight_->save_state(replay);
    write_file_atomically(fs::path(dir) / "replay.bin", replay.data());
  }
}

void Sac::load(const std::string& dir, bool with_replay) {
  const auto bytes = read_file(fs::path(dir) / "sac.bin");
  StateReader in(bytes);
  if (in.read<uint32_t>() != kFormat)
    throw std::runtime_error(fmt::format("'{}/sac.bin' has another format version", dir));
  auto read_into = [&](std::span<float> values, const char* what) {
    const auto stored = in.read_vector<float>();
    if (stored.size() != values.size())
      throw UsageError(
          fmt::format("checkpoint '{}': the {} has {} parameters, the configured network {}", dir,
                      what, stored.size(), values.size()));
    std::copy(stored.begin(), stored.end(), values.begin());
  };
  read_into(actor_.parameters(), "actor");
  for (int j = 0; j < 2; ++j) read_into(critic_.critic(j).parameters(), "critic");
  for (int j = 0; j < 2; ++j) read_into(critic_.target(j).parameters(), "target critic");
  actor_adam_.load_state(in);
  for (int j = 0; j < 2; ++j) critic_.adam(j).load_state(in);
  log_alpha_[0] = in.read<float>();
  alpha_adam_.load_state(in);
  env_steps_ = in.read<int64_t>();
  vector_steps_ = in.read<int64_t>();
  if (probes_) {
    const fs::path path = fs::path(dir) / "probes.bin";
    if (!fs::exists(path))
      throw UsageError(fmt::format(
          "checkpoint '{}' has no probes.bin: it was written without the adaptive discount's "
          "probe critics (discount.critic = separate); resume it with discount.critic = shared",
          dir));
    const auto probe_bytes = read_file(path);
    StateReader probe_in(probe_bytes);
    probes_->load_state(probe_in);
  }
  const fs::path replay = fs::path(dir) / "replay.bin";
  if (with_replay && config_.save_replay && !fs::exists(replay))
    throw UsageError(fmt::format(
        "checkpoint '{}' has no replay.bin: resuming without the replay buffer is not exact; "
        "pass --without-replay to accept that",
        dir));
  if (with_replay && fs::exists(replay)) {
    const auto replay_bytes = read_file(replay);
    StateReader replay_in(replay_bytes);
    buffer_.load_state(replay_in);
    if (hindsight_) hindsight_->load_state(replay_in);
  }
}

}  // namespace gammarl::sac
