#pragma once
// A LibTorch module's parameters as the hand-written fast paths train them: their own tensors'
// memory (no copy, so checkpoints, evaluation and the LibTorch path see the same weights), one
// flat gradient array in parameter order, and the optimiser step over them:
// torch::nn::utils::clip_grad_norm_ then nn::Adam (torch::optim::Adam's maths: beta1 0.9,
// beta2 0.999, no weight decay, no amsgrad).
#include <torch/torch.h>

#include <span>
#include <string>
#include <vector>

#include "gammarl/dist/collective.hpp"
#include "gammarl/nn/dense.hpp"
#include "gammarl/nn/fast_torso.hpp"

namespace gammarl::nn {

class BoundParameters {
 public:
  // Every tensor must be contiguous float32; names are the module's (named_parameters()).
  explicit BoundParameters(const torch::OrderedDict<std::string, torch::Tensor>& named,
                           double adam_eps);

  const ParamTable& table() const { return table_; }

  // Scales the gradients to a global norm of at most max_grad_norm, then one Adam step.
  // In a data-parallel run the gradients are first summed over the ranks (each rank's are
  // its rows' share of the minibatch mean), so every rank clips and steps identically.
  void clip_and_step(double learning_rate, double max_grad_norm);
  // The ranks whose gradients clip_and_step sums (a group of one by default).
  void reduce_over(dist::Collective& ranks) { ranks_ = &ranks; }
  // Gradients of zero: a rank that holds no row of a minibatch adds nothing to the sum.
  void zero_gradients() { std::fill(grads_.begin(), grads_.end(), 0.0f); }
  // The flat gradient array (parameter order), as the last backward pass left it.
  std::span<const float> gradients() const { return grads_; }
  int64_t size() const { return static_cast<int64_t>(grads_.size()); }
  // Adam's per-parameter 1 / (sqrt(v_hat) + eps) (nn::Adam::preconditioner).
  void preconditioner(std::span<float> out) const { adam_.preconditioner(out); }
  // Parameters and Adam's state as one XXH3 hash (ranks compare them to check that they agree).
  uint64_t checksum() const;

  // Adam's moments and step count: three tensors (exp_avg, exp_avg_sq, step), flat.
  std::vector<torch::Tensor> optimizer_state() const;
  void load_optimizer_state(const std::vector<torch::Tensor>& state, const std::string& source);

 private:
  ParamTable table_;
  std::vector<std::span<float>> params_;  // every parameter tensor's data, in order
  std::vector<float> grads_;
  Adam adam_;
  dist::Collective* ranks_ = &dist::solo_process();
};

}  // namespace gammarl::nn
