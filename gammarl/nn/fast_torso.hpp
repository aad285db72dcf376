#pragma once
// nn::Torso (convolutions, then fully connected layers, each followed by the activation)
// evaluated and differentiated by hand on the torso's own parameter memory: nn/conv for the
// convolutions, nn/dense for the rest, no autograd. The caller binds the parameters by the
// names LibTorch gives them (ParamTable).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gammarl/nn/conv.hpp"
#include "gammarl/nn/dense.hpp"
#include "gammarl/nn/network_config.hpp"

namespace gammarl::nn {

// A parameter's data and gradient memory and its shape, by its LibTorch name.
struct ParamRef {
  float* data = nullptr;
  float* grad = nullptr;
  std::vector<int64_t> shape;
};
using ParamTable = std::map<std::string, ParamRef>;

// A Linear layer (prefix.weight, prefix.bias) of the table; throws std::invalid_argument if
// it is missing.
DenseLayer dense_layer(const ParamTable& params, const std::string& prefix);

class FastTorso {
 public:
  FastTorso() = default;
  // The parameters are prefix + "conv<i>.{weight,bias}" and prefix + "fc<i>.{weight,bias}",
  // as nn::Torso names them.
  FastTorso(const ParamTable& params, const std::string& prefix,
            const std::vector<int64_t>& obs_shape, const NetworkConfig& config);

  // observations: batch x obs_shape, row-major (NCHW for images), as the environments give.
  void forward(const float* observations, int64_t batch);
  const float* output() const;  // batch x out_dim, activated
  int64_t out_dim() const { return out_dim_; }

  // Overwrites every parameter's gradient from d_output (batch x out_dim) of the last
  // forward(). d_output is read only.
  void backward(const float* observations, const float* d_output, int64_t batch);

 private:
  std::vector<ConvLayer> convs_;
  DenseStack dense_;
  bool has_dense_ = false;
  int64_t obs_size_ = 0, flat_size_ = 0, out_dim_ = 0;
  std::vector<float> flat_, d_a_, d_b_;
};

}  // namespace gammarl::nn
