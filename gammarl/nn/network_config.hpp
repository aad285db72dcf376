#pragma once
// How to build an actor-critic network; no LibTorch here, so configs can be read anywhere.
#include <cstdint>
#include <string>
#include <vector>

#include "gammarl/core/fields.hpp"

namespace gammarl::nn {

struct NetworkConfig {
  std::string torso = "mlp";            // mlp: flattened observation; cnn: 3x3 convolutions first
  std::vector<int64_t> hidden{64, 64};  // widths of the fully connected layers
  std::string activation = "tanh";      // tanh | relu
  bool shared = false;                  // one torso for actor and critic (else two)
  std::vector<int64_t> conv_channels{16, 16};  // cnn: output channels of each 3x3 convolution
  std::vector<int64_t> conv_strides{1, 2};     // cnn: stride of each convolution (padding 1)
  // Train without LibTorch's per-op dispatch (same maths, algos/ppo/fast_actor_critic.hpp):
  bool fast_mlp = true;  // for mlp torsos
  bool fast_cnn = true;  // for cnn torsos
};

// Every field: its [network] name, doc and what it allows (core/fields.hpp).
void visit_fields(NetworkConfig& config, FieldVisitor& visitor);
// Throws UsageError naming the bad field.
void validate(const NetworkConfig& config);

}  // namespace gammarl::nn
