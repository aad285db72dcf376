#pragma once
// The adaptive discount's probe critics for SAC (discount.critic = "separate";
// docs/discount.md): for every discount the controller measures, a TwinQ (twin_q.hpp, the
// agent's critic class) with one head, its own Polyak targets and optimisers, trained on the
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
#include "gammarl/algos/sac/twin_q.hpp"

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

  int64_t count() const { return static_cast<int64_t>(probes_.size()); }
  TwinQ& probe(int64_t p) { return probes_[static_cast<size_t>(p)]; }
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  void join(const float* observations, const float* actions, int64_t batch);

  int64_t obs_size_, action_size_;
  double tau_;
  std::vector<TwinQ> probes_;  // one head each
  std::vector<float> joined_, y_, q_taken_, q_pi_, q_taken_all_, q_pi_all_;
};

}  // namespace gammarl::sac
