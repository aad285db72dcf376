#pragma once
// The adaptive discount's probe critics for PPO (discount.critic = "separate";
// docs/discount.md): one value network per discount the schedule compares, of identical
// architecture (the agent's critic torso plus one linear output) and identical training
// (the same rollout, the same minibatch order, the same loss and optimiser), sharing no
// parameter, optimiser state, gradient-clip budget or random number with the agent. The
// agent's own critic values gamma_lo only, so the policy learns exactly as a fixed-gamma
// agent would at the same sequence of discounts; A(gamma_lo) and A(gamma_hi) are measured
// symmetrically, one probe each. Probes train as the agent does, without autograd
// (nn/fast_torso, nn/bound_parameters); their LibTorch modules hold the parameters for
// checkpoints.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gammarl/algos/ppo/config.hpp"
#include "gammarl/algos/ppo/data_parallel.hpp"
#include "gammarl/algos/ppo/rollout_advantages.hpp"
#include "gammarl/core/rng.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/bound_parameters.hpp"
#include "gammarl/nn/fast_torso.hpp"
#include "gammarl/nn/network_config.hpp"

namespace gammarl::ppo {

struct ProbeMeasurement {
  discount::Measurement measurement;  // A(g) per probe (ppo/rollout_advantages.hpp)
  double value_loss = 0;              // mean over probes and minibatches, after measuring
};

class ValueProbes {
 public:
  // `ranks`: a data-parallel run's processes (ppo/data_parallel.hpp): the probes train on
  // every rank's rollout as the agent does, and measure the advantages pooled over them.
  ValueProbes(const std::vector<int64_t>& obs_shape, const nn::NetworkConfig& network,
              const PpoConfig& ppo, int64_t count, uint64_t seed,
              dist::Collective& ranks = dist::solo_process());

  // Measures A(gammas[p]) with probe p's values on the rollout (before training, like the
  // agent's advantages), then trains every probe on its own GAE returns.
  ProbeMeasurement measure_and_train(const RolloutView& rollout, const std::vector<double>& gammas,
                                     double learning_rate);

  int64_t count() const { return static_cast<int64_t>(probes_.size()); }
  // Probe p's GAE advantages of the last measure_and_train()'s rollout (T N), as measured.
  std::span<const float> advantages(int64_t p) const {
    const size_t plane = advantages_.size() / probes_.size();
    return std::span<const float>(advantages_).subspan(static_cast<size_t>(p) * plane, plane);
  }
  void save(const std::string& path);  // one file: every probe and its optimiser
  uint64_t checksum() const;           // every probe's parameters and Adam state, hashed
  void load(const std::string& path);

 private:
  // The fast path's view of a probe's parameters (rebuilt when they are loaded).
  struct FastProbe {
    nn::BoundParameters params;
    nn::FastTorso torso;
    nn::DenseStack head;
  };
  struct Probe {
    nn::Torso torso{nullptr};  // LibTorch modules: the parameters, for checkpoints
    torch::nn::Linear head{nullptr};
    std::unique_ptr<FastProbe> fast;  // forward, backward, clip and Adam over them
  };
  void bind(Probe& probe);
  void load_probes(const std::string& path);
  // V(s) of observations (count x obs) into `out`.
  void values(Probe& probe, std::span<const float> observations, float* out);
  // One minibatch step of 0.5 mean((V - target)^2) on this rank's `rows` of a minibatch of
  // `count` rows over every rank; returns their share of the loss.
  double train(Probe& probe, std::span<const int64_t> rows, int64_t count,
               std::span<const float> obs, const float* targets, double learning_rate);

  std::vector<int64_t> obs_shape_;
  nn::NetworkConfig network_;
  int64_t obs_size_ = 1;
  PpoConfig ppo_;
  std::vector<Probe> probes_;
  Rng rng_;  // minibatch order, shared by the probes (the same training for each)
  dist::Collective* ranks_;
  std::vector<int64_t> local_rows_;
  std::vector<float> values_, next_values_, advantages_, returns_;
  std::vector<float> mb_obs_, d_values_, d_features_;
};

}  // namespace gammarl::ppo
