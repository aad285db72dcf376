#pragma once
// Fully connected layers over plain float memory, with cblas_sgemm for the products and
// fused loops (bias + activation; derivative + bias gradient) for the element-wise work, and
// Adam over flat parameter arrays.
//
// Why not LibTorch here: for the small networks of RL (64 x 64 to 256 x 256) the fixed cost
// of LibTorch's dispatch and autograd bookkeeping per operation is several times the
// arithmetic (docs/benchmarks.md). The learners that need the speed (PPO's fast path, SAC)
// write their gradients out by hand on these layers; tests check them against LibTorch.
#include <cstdint>
#include <span>
#include <vector>

#include "gammarl/core/rng.hpp"
#include "gammarl/core/serialize.hpp"
#include "gammarl/nn/kernels.hpp"

namespace gammarl::nn {

// One linear layer y = x W^T + b on memory owned elsewhere (LibTorch's Linear layout).
struct DenseLayer {
  float* weight;       // (out x in), row-major
  float* bias;         // (out)
  float* grad_weight;  // same shapes; written by backward()
  float* grad_bias;
  int64_t in, out;
};

// A stack of layers with the activation after each one but the last (after the last too
// with activate_last: a torso whose output feeds heads). Keeps the activations of the last
// forward() for backward().
class DenseStack {
 public:
  DenseStack() = default;
  DenseStack(std::vector<DenseLayer> layers, Activation activation, bool activate_last = false)
      : layers_(std::move(layers)), activation_(activation), activate_last_(activate_last) {}

  void forward(const float* input, int64_t batch);
  const float* output() const { return activations_.back().data(); }

  // Back-propagates d_output (batch x out of the last layer: with respect to its activated
  // output under activate_last) through the last forward().
  // weight_grads: overwrite every layer's gradients. d_input (batch x (in - d_input_from)),
  // if not null, receives the gradient with respect to the input's columns from
  // d_input_from on (SAC's actor needs dQ/da, the last columns of a critic's input).
  void backward(const float* input, const float* d_output, int64_t batch, bool weight_grads,
                float* d_input = nullptr, int64_t d_input_from = 0);

  // d/d(input) of sum_{b,o} weights[b,o] * J_b,o . tangent, where J_b,o is the gradient of
  // output o of row b with respect to every parameter and `tangent` a direction in parameter
  // space (tangent_layers: per layer its weight and bias directions, LibTorch's layout): the
  // directional derivative of the output along the tangent, differentiated with respect to
  // the input (reverse over forward mode). For SAC's meta-gradient (algos/sac/meta_gradient.hpp).
  // Runs its own forward pass; no activation after the last layer. d_input: (batch x (in -
  // d_input_from)), the input's columns from d_input_from on.
  void tangent_input_gradient(const float* input, const std::vector<DenseLayer>& tangent_layers,
                              const float* weights, int64_t batch, float* d_input,
                              int64_t d_input_from);
  const std::vector<DenseLayer>& layers() const { return layers_; }
  int64_t in() const { return layers_.front().in; }
  int64_t out() const { return layers_.back().out; }

 private:
  std::vector<DenseLayer> layers_;
  Activation activation_ = Activation::relu;
  bool activate_last_ = false;
  std::vector<std::vector<float>> activations_;  // per layer: (batch x out)
  std::vector<float> delta_, delta_next_, bias_sum_;
};

// A multilayer perceptron that owns its parameters as one flat array (and its gradients as
// another, in the same order), so that optimisers, Polyak averaging and checkpoints work on
// one contiguous block.
class Mlp {
 public:
  // Weights and biases ~ U(-1/sqrt(in), 1/sqrt(in)): PyTorch's default Linear
  // initialisation (what Stable-Baselines3's SAC networks start from).
  Mlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out, Activation activation, Rng& rng);
  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);

  void forward(const float* input, int64_t batch) { stack_.forward(input, batch); }
  const float* output() const { return stack_.output(); }
  void backward(const float* input, const float* d_output, int64_t batch, bool weight_grads,
                float* d_input = nullptr, int64_t d_input_from = 0) {
    stack_.backward(input, d_output, batch, weight_grads, d_input, d_input_from);
  }

  std::span<float> parameters() { return params_; }
  std::span<const float> parameters() const { return params_; }
  std::span<float> gradients() { return grads_; }
  // DenseStack::tangent_input_gradient along `tangent` (one value per parameter, in
  // parameters()' order).
  void tangent_input_gradient(const float* input, std::span<const float> tangent,
                              const float* weights, int64_t batch, float* d_input,
                              int64_t d_input_from);
  int64_t in() const { return stack_.in(); }
  int64_t out() const { return stack_.out(); }
  // Layer l's weight (out x in) and bias, for tests that copy them into LibTorch.
  const DenseLayer& layer(size_t l) const { return stack_.layers()[l]; }
  size_t num_layers() const { return stack_.layers().size(); }

 private:
  void bind();  // points the stack's layers into params_ / grads_

  std::vector<int64_t> widths_;  // in, hidden..., out
  Activation activation_;
  std::vector<float> params_, grads_;
  DenseStack stack_;
};

// torch::optim::Adam (beta1 0.9, beta2 0.999, no weight decay, no amsgrad) over flat
// parameter and gradient arrays of one size: SAC's networks and, through BoundParameters,
// PPO's (the one Adam of gammarl).
class Adam {
 public:
  explicit Adam(int64_t size, double eps = 1e-8);
  void step(std::span<float> params, std::span<const float> grads, double learning_rate);
  // The same for parameters held in several arrays (a LibTorch module's tensors, in order),
  // their gradients one contiguous array of the total size.
  void step(std::span<const std::span<float>> params, std::span<const float> grads,
            double learning_rate);
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);
  int64_t steps() const { return step_; }
  // Per parameter, the factor the next step would scale its first moment by, 1 / (sqrt(v_hat)
  // + eps) at the current second moment (the meta-gradients' model of a step: docs/discount.md).
  void preconditioner(std::span<float> out) const;
  std::span<const float> exp_avg() const { return exp_avg_; }
  std::span<const float> exp_avg_sq() const { return exp_avg_sq_; }
  // Restores moments and step count taken from exp_avg(), exp_avg_sq() and steps().
  void set_state(std::span<const float> exp_avg, std::span<const float> exp_avg_sq,
                 int64_t steps);

 private:
  std::vector<float> exp_avg_, exp_avg_sq_;
  int64_t step_ = 0;
  double eps_;
};

}  // namespace gammarl::nn
