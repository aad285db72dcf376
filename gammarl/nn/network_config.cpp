#include "gammarl/nn/network_config.hpp"

#include <fmt/format.h>

#include <utility>

#include "gammarl/core/error.hpp"

namespace gammarl::nn {

void visit_fields(NetworkConfig& n, FieldVisitor& v) {
  v.section("network", "actor-critic network");
  v.field("torso", n.torso, "mlp (flattened observation) or cnn (3x3 convolutions first)",
          one_of({"mlp", "cnn"}));
  v.field("hidden", n.hidden, "widths of the fully connected layers", positive_integer());
  v.field("activation", n.activation, "tanh or relu", one_of({"tanh", "relu"}));
  v.field("shared", n.shared, "one torso for actor and critic");
  v.field("conv_channels", n.conv_channels, "cnn: output channels of each 3x3 convolution",
          positive_integer());
  v.field("conv_strides", n.conv_strides, "cnn: stride of each convolution",
          in_range(1, 4, true, "an integer in [1, 4]"));
  v.field("fast_mlp", n.fast_mlp,
          "mlp: train without LibTorch's per-op dispatch (same maths, faster)");
  v.field("fast_cnn", n.fast_cnn,
          "cnn: train without LibTorch's per-op dispatch (same maths, faster)");
}

void validate(const NetworkConfig& c) {
  check_fields(c, visit_fields);
  if (c.torso == "cnn" && c.conv_channels.size() != c.conv_strides.size())
    throw FieldError("network.conv_strides",
                     fmt::format("network.conv_channels ({} layers) and network.conv_strides "
                                 "({}) must have the same length",
                                 c.conv_channels.size(), c.conv_strides.size()));
  // PPO trains on one path since issue 35; the fields stay so that older config files load.
  for (const auto& [field, on] : {std::pair{"fast_mlp", c.fast_mlp}, std::pair{"fast_cnn", c.fast_cnn}})
    if (!on)
      throw FieldError(
          std::string("network.") + field,
          fmt::format("network.{} = false: PPO's LibTorch training path was removed (gammarl "
                      "built from git b80bb05 or earlier has it); the one path left computes "
                      "the same maths: drop the line or set it to true",
                      field));
}

}  // namespace gammarl::nn
