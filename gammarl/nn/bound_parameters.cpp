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
    : adam_([&] {
        int64_t total = 0;
        for (const auto& item : named) total += item.value().numel();
        return total;
      }(), adam_eps) {
  grads_.assign(adam_.exp_avg().size(), 0.0f);
  int64_t offset = 0;
  for (const auto& item : named) {
    const torch::Tensor& p = item.value();
    if (!p.is_contiguous() || p.scalar_type() != torch::kFloat32)
      throw std::invalid_argument("fast path: parameters must be contiguous float32");
    params_.emplace_back(p.data_ptr<float>(), static_cast<size_t>(p.numel()));
    table_[item.key()] = ParamRef{p.data_ptr<float>(), grads_.data() + offset, p.sizes().vec()};
    offset += p.numel();
  }
}

void BoundParameters::clip_and_step(double learning_rate, double max_grad_norm) {
  // Vectorised through Eigen: the scalar loops were 5% of a Tetris training step.
  if (!ranks_->solo()) ranks_->sum(std::span<float>(grads_));
  const auto n = static_cast<Eigen::Index>(grads_.size());
  Eigen::Map<Eigen::ArrayXf> g(grads_.data(), n);
  // clip_grad_norm_: scale by max / (norm + 1e-6) when that is < 1.
  const double norm_sq = g.cast<double>().square().sum();
  const double clip = max_grad_norm / (std::sqrt(norm_sq) + 1e-6);
  if (clip < 1.0) g *= static_cast<float>(clip);
  adam_.step(params_, grads_, learning_rate);
}

uint64_t BoundParameters::checksum() const {
  StreamingChecksum hash;
  auto add = [&](const void* data, size_t bytes) {
    hash.update(std::string_view(static_cast<const char*>(data), bytes));
  };
  for (const auto& p : params_) add(p.data(), p.size() * sizeof(float));
  add(adam_.exp_avg().data(), adam_.exp_avg().size() * sizeof(float));
  add(adam_.exp_avg_sq().data(), adam_.exp_avg_sq().size() * sizeof(float));
  const int64_t steps = adam_.steps();
  add(&steps, sizeof(steps));
  return hash.digest();
}

std::vector<torch::Tensor> BoundParameters::optimizer_state() const {
  const auto n = static_cast<int64_t>(adam_.exp_avg().size());
  auto flat = [n](std::span<const float> v) {
    return torch::from_blob(const_cast<float*>(v.data()), {n}, torch::kFloat32).clone();
  };
  return {flat(adam_.exp_avg()), flat(adam_.exp_avg_sq()),
          torch::tensor({adam_.steps()}, torch::kInt64)};
}

void BoundParameters::load_optimizer_state(const std::vector<torch::Tensor>& state,
                                           const std::string& source) {
  const auto n = adam_.exp_avg().size();
  if (state.size() != 3 || state[0].numel() != static_cast<int64_t>(n) ||
      state[1].numel() != static_cast<int64_t>(n))
    throw std::runtime_error(fmt::format("'{}' does not match this network", source));
  const torch::Tensor m = state[0].contiguous(), v = state[1].contiguous();
  adam_.set_state({m.data_ptr<float>(), n}, {v.data_ptr<float>(), n}, state[2].item<int64_t>());
}

}  // namespace gammarl::nn
