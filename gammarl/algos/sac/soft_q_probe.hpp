#pragma once
// The adaptive discount's probe critics for SAC (discount.critic = "separate";
// docs/discount.md): for every discount the schedule compares, twin Q networks with their
// own Polyak targets and optimisers, of the agent's critic architecture, trained on the
// agent's sampled batch with soft TD targets at that discount. They share no parameter,
// optimiser state or random number with the agent: the actions they need at s' (targets)
// and at s (the soft value) are the ones the agent's own step drew. The actor maximises the
// agent's critic, never a probe's, so both probes' V(s) are biased alike (the asymmetry of
// the shared heads, where the actor exploited head 0's errors, is gone).
#include <cstdint>
#include <span>
#include <vector>

#include "gammarl/algos/sac/config.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/core/serialize.hpp"
#include "gammarl/discount/measurement.hpp"
#include "gammarl/nn/dense.hpp"

namespace gammarl::sac {

struct Batch;

// What the agent's gradient step drew, for the probes to reuse.
struct PolicySamples {
  std::span<const float> next_actions, next_log_probs;  // a' ~ pi(.|s'), (B x D), (B)
  std::span<const float> actions, log_probs;            // a_pi ~ pi(.|s), (B x D), (B)
  double alpha = 0;                                     // the temperature of the step
};

struct ProbeStepStats {
  // A(gamma_p) per probe, probe 0's first twin's mean squared TD error, per-sample moments of
  // probes 0 and 1.
  discount::Measurement measurement;
  double critic_loss = 0;  // summed over probes
};

class SoftQProbes {
 public:
  SoftQProbes(int64_t obs_size, int64_t action_size, const SacConfig& config, int64_t count,
              uint64_t seed);

  // One gradient step of every probe (A(gamma_p) from the twins as they are, then their
  // update, then the targets), gammas[p] for probe p.
  ProbeStepStats step(const Batch& batch, const PolicySamples& pi,
                      const std::vector<double>& gammas, double learning_rate);

  int64_t count() const { return static_cast<int64_t>(critics_.size() / 2); }
  nn::Mlp& critic(int64_t probe, int j) { return critics_[static_cast<size_t>(2 * probe + j)]; }
  nn::Mlp& target(int64_t probe, int j) { return targets_[static_cast<size_t>(2 * probe + j)]; }
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  void join(const float* observations, const float* actions, int64_t batch);

  int64_t obs_size_, action_size_;
  double tau_;
  std::vector<nn::Mlp> critics_, targets_;  // probe p: critics_[2p], critics_[2p + 1]
  std::vector<nn::Adam> adams_;
  std::vector<float> joined_, min_q_, y_, q_taken_, d_q_, q_pi_, advantages_;
};

}  // namespace gammarl::sac
