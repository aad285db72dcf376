#include "gammarl/nn/dense.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gammarl::nn {

void DenseStack::forward(const float* input, int64_t batch) {
  activations_.resize(layers_.size());
  const float* x = input;
  for (size_t l = 0; l < layers_.size(); ++l) {
    const DenseLayer& layer = layers_[l];
    std::vector<float>& y = activations_[l];
    y.resize(static_cast<size_t>(batch * layer.out));
    gemm_abt(x, layer.weight, y.data(), batch, layer.out, layer.in);
    if (l + 1 == layers_.size() && !activate_last_)
      add_bias(y.data(), layer.bias, batch, layer.out);
    else
      add_bias_activate(y.data(), layer.bias, batch, layer.out, activation_);
    x = y.data();
  }
}

void DenseStack::backward(const float* input, const float* d_output, int64_t batch,
                          bool weight_grads, float* d_input, int64_t d_input_from) {
  // Both buffers take the widest layer once, so the ping-pong below never reallocates.
  int64_t widest = 0;
  for (const DenseLayer& layer : layers_) widest = std::max({widest, layer.in, layer.out});
  delta_.resize(static_cast<size_t>(batch * widest));
  delta_next_.resize(static_cast<size_t>(batch * widest));
  bias_sum_.resize(static_cast<size_t>(widest));
  const DenseLayer& top = layers_.back();
  const float* delta = d_output;  // the top layer's delta is the caller's, read in place
  if (activate_last_) {  // d_output is with respect to the activated output
    std::copy_n(d_output, batch * top.out, delta_next_.data());
    mask_and_sum(delta_next_.data(), activations_.back().data(), batch, top.out,
                 weight_grads ? top.grad_bias : bias_sum_.data(), activation_);
    delta = delta_next_.data();
  } else if (weight_grads) {
    column_sums(delta, batch, top.out, top.grad_bias);
  }
  for (size_t l = layers_.size(); l-- > 0;) {
    const DenseLayer& layer = layers_[l];
    const float* below = l == 0 ? input : activations_[l - 1].data();
    if (weight_grads) gemm_atb(delta, below, layer.grad_weight, layer.out, layer.in, batch);
    if (l == 0) {
      // Only the input columns asked for: SAC's actor needs dQ/da, not dQ/ds.
      if (d_input)
        gemm_ab(delta, layer.weight + d_input_from, d_input, batch, layer.in - d_input_from,
                layer.out, layer.in);
      break;
    }
    float* next = delta == delta_.data() ? delta_next_.data() : delta_.data();
    gemm_ab(delta, layer.weight, next, batch, layer.in, layer.out, layer.in);
    float* sum = weight_grads ? layers_[l - 1].grad_bias : bias_sum_.data();
    mask_and_sum(next, below, batch, layer.in, sum, activation_);
    delta = next;
  }
}

void DenseStack::tangent_input_gradient(const float* input,
                                        const std::vector<DenseLayer>& tangent,
                                        const float* weights, int64_t batch, float* d_input,
                                        int64_t d_input_from) {
  if (activate_last_ || tangent.size() != layers_.size())
    throw std::invalid_argument("tangent_input_gradient: one tangent per layer, no last activation");
  using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Map = Eigen::Map<const Mat>;
  forward(input, batch);
  const size_t L = layers_.size();
  const bool relu = activation_ == Activation::relu;
  auto below = [&](size_t l) {
    return l == 0 ? Map(input, batch, layers_[0].in) : Map(activations_[l - 1].data(), batch, layers_[l].in);
  };
  // Tangent forward: pre-activation tangents P_l = H_{l-1} dW^T + Hdot_{l-1} W^T + db, and
  // Hdot_l = s'(pre_l) (.) P_l (the last layer has no activation).
  std::vector<Mat> p(L), d1(L);  // d1: s'(pre_l), from the activations (relu: H > 0; tanh: 1 - H^2)
  Mat h_dot;
  for (size_t l = 0; l < L; ++l) {
    const DenseLayer& w = layers_[l];
    const DenseLayer& t = tangent[l];
    const Map W(w.weight, w.out, w.in), dW(t.weight, w.out, w.in);
    p[l] = below(l) * dW.transpose();
    if (l > 0) p[l] += h_dot * W.transpose();
    p[l].rowwise() += Eigen::Map<const Eigen::RowVectorXf>(t.bias, w.out);
    if (l + 1 < L) {
      const Map H(activations_[l].data(), batch, w.out);
      d1[l] = relu ? Mat((H.array() > 0).cast<float>()) : Mat(1.0f - H.array().square());
      h_dot = d1[l].cwiseProduct(p[l]);
    }
  }
  // Reverse: adjoints of Hdot (gd) and of H (g), from gd_L = weights, g_L = 0.
  Mat gd = Map(weights, batch, layers_.back().out), g;
  for (size_t l = L; l-- > 0;) {
    const DenseLayer& w = layers_[l];
    const Map W(w.weight, w.out, w.in), dW(tangent[l].weight, w.out, w.in);
    Mat t = gd, pre_adj;  // adjoints of P_l and of pre_l
    if (l + 1 < L) {
      t = gd.cwiseProduct(d1[l]);
      pre_adj = g.cwiseProduct(d1[l]);
      if (!relu) {  // s''(pre) = -2 H (1 - H^2)
        const Map H(activations_[l].data(), batch, w.out);
        pre_adj += Mat(gd.array() * p[l].array() * (-2.0f * H.array() * d1[l].array()));
      }
    }
    Mat g_below = t * dW;
    if (pre_adj.size() > 0) g_below += pre_adj * W;
    if (l == 0) {
      const int64_t cols = w.in - d_input_from;
      Eigen::Map<Mat>(d_input, batch, cols) = g_below.rightCols(cols);
      break;
    }
    gd = t * W;
    g = std::move(g_below);
  }
}

// --- Mlp ---

Mlp::Mlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out, Activation activation,
         Rng& rng)
    : activation_(activation) {
  widths_.push_back(in);
  widths_.insert(widths_.end(), hidden.begin(), hidden.end());
  widths_.push_back(out);
  for (int64_t w : widths_)
    if (w <= 0) throw std::invalid_argument("Mlp: every layer width must be positive");
  size_t total = 0;
  for (size_t l = 0; l + 1 < widths_.size(); ++l)
    total += static_cast<size_t>(widths_[l] * widths_[l + 1] + widths_[l + 1]);
  params_.resize(total);
  grads_.assign(total, 0.0f);
  size_t k = 0;
  for (size_t l = 0; l + 1 < widths_.size(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(widths_[l]));
    const size_t n = static_cast<size_t>(widths_[l] * widths_[l + 1] + widths_[l + 1]);
    for (size_t i = 0; i < n; ++i, ++k) params_[k] = static_cast<float>(rng.uniform(-bound, bound));
  }
  bind();
}

Mlp::Mlp(const Mlp& other)
    : widths_(other.widths_),
      activation_(other.activation_),
      params_(other.params_),
      grads_(other.grads_) {
  bind();
}

Mlp& Mlp::operator=(const Mlp& other) {
  if (this == &other) return *this;
  widths_ = other.widths_;
  activation_ = other.activation_;
  params_ = other.params_;
  grads_ = other.grads_;
  bind();
  return *this;
}

void Mlp::bind() {
  std::vector<DenseLayer> layers;
  size_t k = 0;
  for (size_t l = 0; l + 1 < widths_.size(); ++l) {
    const int64_t in = widths_[l], out = widths_[l + 1];
    DenseLayer layer{params_.data() + k,
                     params_.data() + k + in * out,
                     grads_.data() + k,
                     grads_.data() + k + in * out,
                     in,
                     out};
    layers.push_back(layer);
    k += static_cast<size_t>(in * out + out);
  }
  stack_ = DenseStack(std::move(layers), activation_);
}

void Mlp::tangent_input_gradient(const float* input, std::span<const float> tangent,
                                 const float* weights, int64_t batch, float* d_input,
                                 int64_t d_input_from) {
  if (tangent.size() != params_.size())
    throw std::invalid_argument("Mlp::tangent_input_gradient: one tangent value per parameter");
  std::vector<DenseLayer> layers;
  for (const DenseLayer& l : stack_.layers()) {
    auto at = [&](const float* p) { return const_cast<float*>(tangent.data()) + (p - params_.data()); };
    layers.push_back({at(l.weight), at(l.bias), nullptr, nullptr, l.in, l.out});
  }
  stack_.tangent_input_gradient(input, layers, weights, batch, d_input, d_input_from);
}

// --- Adam ---

Adam::Adam(int64_t size, double eps)
    : exp_avg_(static_cast<size_t>(size), 0.0f),
      exp_avg_sq_(static_cast<size_t>(size), 0.0f),
      eps_(eps) {}

void Adam::step(std::span<float> params, std::span<const float> grads, double learning_rate) {
  const std::span<float> one[] = {params};
  step(std::span<const std::span<float>>(one), grads, learning_rate);
}

void Adam::step(std::span<const std::span<float>> params, std::span<const float> grads,
                double learning_rate) {
  size_t total = 0;
  for (const auto& p : params) total += p.size();
  if (total != exp_avg_.size() || grads.size() != exp_avg_.size())
    throw std::invalid_argument("Adam::step: parameter and gradient sizes must match");
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999;
  ++step_;
  const double bias1 = 1.0 - std::pow(kBeta1, static_cast<double>(step_));
  const double bias2 = 1.0 - std::pow(kBeta2, static_cast<double>(step_));
  const auto n = static_cast<Eigen::Index>(grads.size());
  Eigen::Map<Eigen::ArrayXf> m(exp_avg_.data(), n), v(exp_avg_sq_.data(), n);
  Eigen::Map<const Eigen::ArrayXf> g(grads.data(), n);
  m = static_cast<float>(kBeta1) * m + static_cast<float>(1.0 - kBeta1) * g;
  v = static_cast<float>(kBeta2) * v + static_cast<float>(1.0 - kBeta2) * g * g;
  const float step_size = static_cast<float>(learning_rate / bias1);
  const float sqrt_bias2 = static_cast<float>(std::sqrt(bias2));
  const auto eps = static_cast<float>(eps_);
  Eigen::Index k = 0;
  for (const auto& p : params) {
    const auto size = static_cast<Eigen::Index>(p.size());
    Eigen::Map<Eigen::ArrayXf> w(p.data(), size);
    w -= step_size * m.segment(k, size) / (v.segment(k, size).sqrt() / sqrt_bias2 + eps);
    k += size;
  }
}

void Adam::preconditioner(std::span<float> out) const {
  if (out.size() != exp_avg_sq_.size())
    throw std::invalid_argument("Adam::preconditioner: one value per parameter");
  const double bias2 = 1.0 - std::pow(0.999, static_cast<double>(std::max<int64_t>(step_, 1)));
  const double sqrt_bias2 = std::sqrt(bias2);
  for (size_t k = 0; k < out.size(); ++k)
    out[k] = static_cast<float>(1.0 / (std::sqrt(static_cast<double>(exp_avg_sq_[k])) / sqrt_bias2 + eps_));
}

void Adam::set_state(std::span<const float> exp_avg, std::span<const float> exp_avg_sq,
                     int64_t steps) {
  if (exp_avg.size() != exp_avg_.size() || exp_avg_sq.size() != exp_avg_sq_.size())
    throw std::runtime_error("Adam state does not match the network size");
  std::copy(exp_avg.begin(), exp_avg.end(), exp_avg_.begin());
  std::copy(exp_avg_sq.begin(), exp_avg_sq.end(), exp_avg_sq_.begin());
  step_ = steps;
}

void Adam::save_state(StateWriter& out) const {
  out.write_vector(exp_avg_);
  out.write_vector(exp_avg_sq_);
  out.write(step_);
}

void Adam::load_state(StateReader& in) {
  auto m = in.read_vector<float>();
  auto v = in.read_vector<float>();
  if (m.size() != exp_avg_.size() || v.size() != exp_avg_sq_.size())
    throw std::runtime_error("Adam state in the checkpoint does not match the network size");
  exp_avg_ = std::move(m);
  exp_avg_sq_ = std::move(v);
  step_ = in.read<int64_t>();
}

}  // namespace gammarl::nn
