#include "gammarl/nn/fast_torso.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace gammarl::nn {
namespace {
const ParamRef& find(const ParamTable& params, const std::string& name) {
  const auto it = params.find(name);
  if (it == params.end())
    throw std::invalid_argument(fmt::format("fast path: the network has no parameter '{}'", name));
  return it->second;
}
}  // namespace

DenseLayer dense_layer(const ParamTable& params, const std::string& prefix) {
  const ParamRef& w = find(params, prefix + ".weight");
  const ParamRef& b = find(params, prefix + ".bias");
  return DenseLayer{w.data, b.data, w.grad, b.grad, w.shape.at(1), w.shape.at(0)};
}

FastTorso::FastTorso(const ParamTable& params, const std::string& prefix,
                     const std::vector<int64_t>& obs_shape, const NetworkConfig& config) {
  const Activation activation =
      config.activation == "relu" ? Activation::relu : Activation::tanh;
  obs_size_ = 1;
  for (int64_t d : obs_shape) obs_size_ *= d;
  flat_size_ = obs_size_;
  if (config.torso == "cnn") {
    if (obs_shape.size() != 3)
      throw std::invalid_argument("fast path: a cnn torso needs (channels, height, width)");
    ConvShape shape;
    shape.in_channels = obs_shape[0];
    shape.height = obs_shape[1];
    shape.width = obs_shape[2];
    for (size_t i = 0; i < config.conv_channels.size(); ++i) {
      const std::string name = fmt::format("{}conv{}", prefix, i);
      const ParamRef& w = find(params, name + ".weight");
      const ParamRef& b = find(params, name + ".bias");
      shape.out_channels = config.conv_channels[i];
      shape.stride = config.conv_strides[i];
      if (w.shape != std::vector<int64_t>{shape.out_channels, shape.in_channels, 3, 3})
        throw std::invalid_argument(fmt::format("fast path: '{}' has an unexpected shape", name));
      convs_.emplace_back(w.data, b.data, w.grad, b.grad, shape, activation);
      ConvShape next;
      next.in_channels = shape.out_channels;
      next.height = shape.out_height();
      next.width = shape.out_width();
      shape = next;
    }
    flat_size_ = shape.in_size();
  }
  std::vector<DenseLayer> layers;
  for (size_t i = 0; i < config.hidden.size(); ++i)
    layers.push_back(dense_layer(params, fmt::format("{}fc{}", prefix, i)));
  has_dense_ = !layers.empty();
  out_dim_ = has_dense_ ? layers.back().out : flat_size_;
  if (has_dense_ && layers.front().in != flat_size_)
    throw std::invalid_argument("fast path: the first fully connected layer does not fit");
  dense_ = DenseStack(std::move(layers), activation, /*activate_last=*/true);
}

void FastTorso::forward(const float* observations, int64_t batch) {
  const float* x = observations;
  for (ConvLayer& conv : convs_) {
    conv.forward(x, batch);
    x = conv.output();
  }
  // NCHW convolution outputs are already in LibTorch's flatten order (C, H, W).
  if (has_dense_)
    dense_.forward(x, batch);
  else
    flat_.assign(x, x + batch * flat_size_);  // no dense layer: the features are x itself
}

const float* FastTorso::output() const { return has_dense_ ? dense_.output() : flat_.data(); }

void FastTorso::backward(const float* observations, const float* d_output, int64_t batch) {
  const float* flat = convs_.empty() ? observations : convs_.back().output();
  if (convs_.empty()) {
    if (has_dense_) dense_.backward(flat, d_output, batch, true);
    return;
  }
  d_a_.resize(static_cast<size_t>(batch * flat_size_));
  if (has_dense_)
    dense_.backward(flat, d_output, batch, true, d_a_.data());
  else
    std::copy_n(d_output, batch * flat_size_, d_a_.data());
  for (size_t l = convs_.size(); l-- > 0;) {
    float* d_input = nullptr;
    if (l > 0) {
      d_b_.resize(static_cast<size_t>(batch * convs_[l].shape().in_size()));
      d_input = d_b_.data();
    }
    convs_[l].backward(d_a_.data(), batch, d_input);
    if (l > 0) std::swap(d_a_, d_b_);
  }
}

}  // namespace gammarl::nn
