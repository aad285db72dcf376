#include "gammarl/nn/bound_parameters.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gammarl/core/files.hpp"

namespace gammarl::nn {

BoundParameters::BoundParameters(const torch::OrderedDict<std::string, torch::Tensor>& named,
                                 double adam_eps)
    : adam_eps_(adam_eps) {
  int64_t total = 0;
  for (const auto& item : named) total += item.value().numel();
  grads_.assign(static_cast<size_t>(total), 0.0f);
  int64_t offset = 0;
  for (const auto& item : named) {
    const torch::Tensor& p = item.value();
    if (!p.is_contiguous() || p.scalar_type() != torch::kFloat32)
      throw std::invalid_argument("fast path: parameters must be contiguous float32");
    params_.push_back(p.data_ptr<float>());
    sizes_.push_back(p.numel());
    table_[item.key()] = ParamRef{p.data_ptr<float>(), grads_.data() + offset, p.sizes().vec()};
    offset += p.numel();
  }
  exp_avg_.assign(grads_.size(), 0.0f);
  exp_avg_sq_.assign(grads_.size(), 0.0f);
}

void BoundParameters::clip_and_step(double learning_rate, double max_grad_norm) {
  // Vectorised through Eigen: the scalar loops were 5% of a Tetris training step.
  if (!ranks_->solo()) ranks_->sum(std::span<float>(grads_));
  const auto n = static_cast<Eigen::Index>(grads_.size());
  Eigen::Map<Eigen::ArrayXf> g(grads_.data(), n), m(exp_avg_.data(), n), v(exp_avg_sq_.data(), n);
  // clip_grad_norm_: scale by max / (norm + 1e-6) when that is < 1.
  const double norm_sq = g.cast<double>().square().sum();
  const double clip = max_grad_norm / (std::sqrt(norm_sq) + 1e-6);
  if (clip < 1.0) g *= static_cast<float>(clip);
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999;
  ++adam_step_;
  const double bias1 = 1.0 - std::pow(kBeta1, static_cast<double>(adam_step_));
  const double bias2 = 1.0 - std::pow(kBeta2, static_cast<double>(adam_step_));
  const float step_size = static_cast<float>(learning_rate / bias1);
  const float sqrt_bias2 = static_cast<float>(std::sqrt(bias2));
  const float eps = static_cast<float>(adam_eps_);
  m = static_cast<float>(kBeta1) * m + static_cast<float>(1.0 - kBeta1) * g;
  v = static_cast<float>(kBeta2) * v + static_cast<float>(1.0 - kBeta2) * g * g;
  Eigen::Index k = 0;
  for (size_t p = 0; p < params_.size(); ++p) {
    Eigen::Map<Eigen::ArrayXf> w(params_[p], sizes_[p]);
    w -= step_size * m.segment(k, sizes_[p]) / (v.segment(k, sizes_[p]).sqrt() / sqrt_bias2 + eps);
    k += sizes_[p];
  }
}

uint64_t BoundParameters::checksum() const {
  StreamingChecksum hash;
  auto add = [&](const void* data, size_t bytes) {
    hash.update(std::string_view(static_cast<const char*>(data), bytes));
  };
  for (size_t p = 0; p < params_.size(); ++p)
    add(params_[p], static_cast<size_t>(sizes_[p]) * sizeof(float));
  add(exp_avg_.data(), exp_avg_.size() * sizeof(float));
  add(exp_avg_sq_.data(), exp_avg_sq_.size() * sizeof(float));
  add(&adam_step_, sizeof(adam_step_));
  return hash.digest();
}

std::vector<torch::Tensor> BoundParameters::optimizer_state() const {
  const auto n = static_cast<int64_t>(exp_avg_.size());
  return {torch::from_blob(const_cast<float*>(exp_avg_.data()), {n}, torch::kFloat32).clone(),
          torch::from_blob(const_cast<float*>(exp_avg_sq_.data()), {n}, torch::kFloat32).clone(),
          torch::tensor({adam_step_}, torch::kInt64)};
}

void BoundParameters::load_optimizer_state(const std::vector<torch::Tensor>& state,
                                           const std::string& source) {
  if (state.size() != 3 || state[0].numel() != static_cast<int64_t>(exp_avg_.size()) ||
      state[1].numel() != static_cast<int64_t>(exp_avg_sq_.size()))
    throw std::runtime_error(fmt::format("'{}' does not match this network", source));
  std::copy_n(state[0].contiguous().data_ptr<float>(), exp_avg_.size(), exp_avg_.begin());
  std::copy_n(state[1].contiguous().data_ptr<float>(), exp_avg_sq_.size(), exp_avg_sq_.begin());
  adam_step_ = state[2].item<int64_t>();
}

}  // namespace gammarl::nn
