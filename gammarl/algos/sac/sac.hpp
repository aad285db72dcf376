#pragma once
// Soft Actor-Critic (Haarnoja et al. 2018) with twin critics, Polyak-averaged target
// critics, a tanh-squashed Gaussian actor and automatic entropy tuning; experience from N
// parallel environments feeds one replay buffer. Defaults: Stable-Baselines3.
//
// Every critic has one output per discount of the schedule (gammas()[h] for head h): head 0
// is the learning discount, whose min over the twins the actor maximises; the adaptive
// schedule's gamma_hi head is trained alongside on its own TD targets, so that A(gamma_lo)
// and A(gamma_hi) can be compared on every batch (algos/sac/targets.hpp).
//
// The networks are nn::Mlp (plain float memory, cblas products) and the gradients of the
// three losses are written out by hand (docs/sac.md derives them); tests compare them with
// LibTorch autograd. One gradient step at SB3's sizes costs ~16 256x256x256 products; the
// per-operation cost of LibTorch would add several times that (docs/benchmarks.md).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gammarl/algos/sac/config.hpp"
#include "gammarl/algos/sac/her.hpp"
#include "gammarl/algos/sac/replay_buffer.hpp"
#include "gammarl/algos/sac/soft_q_probe.hpp"
#include "gammarl/algos/sac/twin_q.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/core/space.hpp"
#include "gammarl/core/vector_env.hpp"
#include "gammarl/nn/dense.hpp"

namespace gammarl::sac {

// A batch of transitions, as the replay buffer samples them.
struct Batch {
  int64_t size = 0;
  std::vector<float> observations, actions, rewards, next_observations, terminated;
  void resize(int64_t batch, int64_t obs_size, int64_t action_size);
};

// What one gradient step measured.
struct StepStats {
  double critic_loss = 0;  // 0.5 sum over twins and heads of the mean squared TD error
  double actor_loss = 0;   // mean(alpha log pi - min_j Q_j,0)
  double alpha = 0;        // the temperature used in this step
  double entropy = 0;      // -mean log pi(a_pi|s)
  double q_mean = 0;       // mean min_j Q_j,0(s, a) of the batch
  // A(gamma_h) per head, the mean squared TD error of critic 1, head 0 (the learning
  // discount), and with two heads or more the per-sample moments of heads 0 and 1.
  discount::Measurement measurement;

  // Sums over an iteration's gradient steps, and their means (moments pooled, not divided).
  StepStats& operator+=(const StepStats& o) {
    for (double StepStats::*term : kTerms) this->*term += o.*term;
    measurement += o.measurement;
    return *this;
  }
  StepStats& operator/=(double steps) {
    for (double StepStats::*term : kTerms) this->*term /= steps;
    measurement.average_over(steps);
    return *this;
  }
  static constexpr double StepStats::*kTerms[] = {&StepStats::critic_loss, &StepStats::actor_loss,
                                                  &StepStats::alpha, &StepStats::entropy,
                                                  &StepStats::q_mean};
};

// Averages over the gradient steps of one iteration (run()).
struct IterationStats {
  int64_t gradient_steps = 0;
  StepStats mean;
  // The probe critics' measurements, when they trained (probe_gammas not empty): means over
  // the steps, moments over every sample of every step.
  int64_t probe_steps = 0;
  discount::Measurement probe_measurement;
  double probe_critic_loss = 0;
  // With run()'s meta = true: the one-step meta-gradient dJ'/dgamma of the iteration's first
  // gradient step (algos/sac/meta_gradient.hpp); none without a gradient step.
  std::optional<double> meta_gradient;
};

class Sac {
 public:
  // probes > 0 builds that many probe critics (SoftQProbes) for the adaptive discount; goal
  // describes a goal-conditioned environment (needed when config.her is on).
  Sac(const SacConfig& config, const Space& observation_space, const Space& action_space,
      int64_t heads, uint64_t seed, int64_t probes = 0,
      const std::optional<GoalSpec>& goal = std::nullopt);

  // Steps every environment `vector_steps` times: uniform random actions for the first
  // learning_starts env steps, then the stochastic policy; every transition goes into the
  // replay buffer; every train_freq vector steps (once past learning_starts) it takes
  // gradient_steps gradient steps with discounts `gammas` (one per critic head); after each,
  // the probe critics (if any) step at `probe_gammas` (none: they rest).
  // on_episode(e, t) for each episode that ends, t the vector step (0-based) it ended in.
  IterationStats run(VectorEnv& envs, int64_t vector_steps, const std::vector<double>& gammas,
                     double learning_rate,
                     const std::function<void(const EpisodeRecord&, int64_t)>& on_episode,
                     const std::vector<double>& probe_gammas = {}, int64_t learning_head = 0,
                     bool meta = false);

  // Whether gradient steps measure the agent's A(gamma) (StepStats::measurement's advantage;
  // default yes). Without it a step saves the twins' pass at (s, a_pi) before their update,
  // which only that measurement uses, and the advantage is left empty.
  void set_measure_advantage(bool measure) { measure_advantage_ = measure; }

  // One gradient step on `batch` (critics, then actor and temperature, then targets).
  // noise_next and noise_pi (batch x action_size each) are the standard normal draws of the
  // actions sampled at s' (for the TD target) and at s (for the actor loss).
  // meta: also keep this step's actor trace dphi'/dgamma (algos/sac/meta_gradient.hpp) for
  // meta_gradient(); one critic head.
  StepStats gradient_step(const Batch& batch, std::span<const float> noise_next,
                          std::span<const float> noise_pi, const std::vector<double>& gammas,
                          double learning_rate, bool meta = false);
  // dJ'/dgamma of the last gradient_step(meta = true): grad_phi J'(phi') . dphi'/dgamma, with
  // J' = mean_b [min_j Q^ref_j(s, a_pi) - alpha log pi(a_pi|s)] on `batch` (another batch than
  // the step's), a_pi drawn with `noise`, Q^ref the critic trained at the reference discount.
  double meta_gradient(const Batch& batch, std::span<const float> noise, TwinQ& reference,
                       double alpha);
  // The actor's trace dphi'/dgamma of the last meta step (empty: none).
  const std::vector<float>& meta_actor_trace() const { return meta_actor_trace_; }
  // The same with a batch sampled from the buffer and noise from rng().
  StepStats gradient_step(const std::vector<double>& gammas, double learning_rate,
                          bool meta = false);

  // Actions in (-1, 1) (the replay buffer's scale) for count observations: sampled, or
  // tanh(mean) when greedy.
  void act(const float* observations, int64_t count, bool greedy, float* squashed);
  // Maps (-1, 1) actions to the environment's bounds: low + (a + 1) (high - low) / 2.
  void to_env_actions(std::span<const float> squashed, std::span<float> env_actions) const;

  const SacConfig& config() const { return config_; }
  int64_t action_size() const { return action_size_; }
  int64_t env_steps() const { return env_steps_; }
  double alpha() const;
  nn::Mlp& actor() { return actor_; }
  const nn::Adam& actor_adam() const { return actor_adam_; }
  SoftQProbes* probes() { return probes_.get(); }
  nn::Mlp& critic(int j) { return critic_.critic(j); }
  nn::Mlp& target(int j) { return critic_.target(j); }
  const nn::Adam& critic_adam(int j) const { return critic_.adam(j); }
  ReplayBuffer& buffer() { return buffer_; }
  // What the last gradient step drew (a' at s', a_pi at s, alpha), for the probes.
  PolicySamples last_samples() const;
  Rng& rng() { return rng_; }
  float log_alpha_gradient() const { return log_alpha_grad_[0]; }

  // Networks, optimisers, temperature and counters in dir/sac.bin; the replay buffer in
  // dir/replay.bin when save_replay is on (without it a resumed run starts an empty buffer).
  void save(const std::string& dir) const;
  // with_replay = false skips replay.bin (acting only).
  void load(const std::string& dir, bool with_replay = true);

 private:
  // Actor forward at `observations` with `noise`: fills action_ (B x D), log_prob_ (B) and
  // what backward needs. Keeps the actor's activations for actor_backward().
  void sample_actions(const float* observations, int64_t batch, const float* noise);
  // Critic inputs [s, a] (B x (obs + D)).
  void join(const float* observations, const float* actions, int64_t batch);
  // The gradient of mean_b (alpha log pi(a_pi|s) - min_j Q_j,head(s, a_pi)) into the actor's
  // gradients, through `critic` as it is now, after sample_actions(observations, B, noise);
  // leaves joined_ = [s, a_pi] and q_pi_ (both twins, B x H each). Adds the loss and the
  // entropy to `stats` when given.
  void actor_backward(TwinQ& critic, int64_t head, const float* observations, int64_t B,
                      std::span<const float> noise, double alpha, StepStats* stats);
  // Samples a batch from the buffer (with hindsight relabelling when on) into batch_.
  void sample_batch();
  // The meta step's pieces, in gradient_step's order (algos/sac/meta_gradient.hpp): dy/dgamma
  // after the TD targets; d/dgamma grad L_Q at theta before the critics' step and their traces
  // z_j after it; grad_phi D after the actor's loss gradient; the actor's trace after its step.
  void meta_td_derivative(const Batch& batch, double alpha);
  void meta_critic_directions(int64_t batch);
  void meta_critic_traces(double learning_rate);
  void meta_actor_direction(const float* observations, int64_t batch,
                            std::span<const float> noise_pi);
  void meta_actor_trace(double learning_rate);

  SacConfig config_;
  int64_t obs_size_, action_size_, heads_;
  std::vector<float> action_low_, action_high_;
  nn::Mlp actor_;
  nn::Adam actor_adam_;
  TwinQ critic_;
  std::vector<float> log_alpha_{0.0f}, log_alpha_grad_{0.0f};
  nn::Adam alpha_adam_{1};
  double target_entropy_;
  ReplayBuffer buffer_;
  Rng rng_;
  std::unique_ptr<SoftQProbes> probes_;
  std::unique_ptr<Hindsight> hindsight_;
  std::vector<int64_t> sampled_rows_;
  std::vector<uint8_t> ended_;
  std::vector<float> next_action_keep_, next_log_prob_keep_, pi_action_keep_, pi_log_prob_keep_;
  double last_alpha_ = 0;
  int64_t learning_head_ = 0;  // the critic head the actor maximises (run()'s argument)
  bool measure_advantage_ = true;
  int64_t env_steps_ = 0, vector_steps_ = 0;
  std::vector<float> meta_actor_trace_;              // dphi'/dgamma (meta_gradient.hpp)
  std::vector<std::vector<float>> meta_critic_dir_;  // per twin: d/dgamma grad L_Q, then z
  std::vector<float> meta_dy_, meta_w_, meta_da_, meta_actor_d_, meta_keep_;

  // Work buffers, sized once per batch size.
  Batch batch_;
  std::vector<float> noise_a_, noise_b_;
  std::vector<float> action_, log_prob_, pre_tanh_, std_, clamped_, d_actor_;
  std::vector<float> joined_, targets_y_, min_q_, min_q_taken_, v_before_, q_pi_, d_q_, d_joined_;
  std::vector<float> obs_copy_, squashed_, env_actions_, next_obs_;
  std::vector<double> d_action_sum_;  // dL/da summed over the twins (B x D)
};

}  // namespace gammarl::sac
