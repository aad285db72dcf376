#include "gammarl/export/ppo_policy_graph.hpp"

#include <fmt/format.h>

#include <map>

#include "gammarl/algos/ppo/normalization.hpp"
#include "gammarl/core/env.hpp"
#include "gammarl/export/policy_graph.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/torch_io.hpp"
#include "gammarl/train/run_config.hpp"

namespace gammarl::exporting {
namespace {

using Params = std::map<std::string, torch::Tensor>;

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

DenseLayer dense(const Params& params, const std::string& prefix) {
  const torch::Tensor& w = params.at(prefix + ".weight");
  DenseLayer layer;
  layer.out = w.size(0);
  layer.in = w.size(1);
  layer.weight = values_of(w);
  layer.bias = values_of(params.at(prefix + ".bias"));
  return layer;
}

}  // namespace

void read_ppo_policy(const train::RunConfig& config, const std::string& checkpoint, const Env& env,
              int64_t heads, PolicyGraph& g) {
  const Space& obs = env.observation_space();
  nn::ActorCritic network(obs.shape(), g.action_size, heads, config.network, !g.discrete());
  nn::load_torch(network, checkpoint + "/model.pt");
  Params params;
  for (const auto& item : network->named_parameters()) params[item.key()] = item.value();
  g.activation = config.network.activation;
  if (config.network.torso == "cnn") {
    g.input_shape = obs.shape();
    int64_t channels = obs.shape()[0], height = obs.shape()[1], width = obs.shape()[2];
    for (size_t i = 0; i < config.network.conv_channels.size(); ++i) {
      const std::string prefix = fmt::format("actor_torso.conv{}", i);
      const torch::Tensor& w = params.at(prefix + ".weight");
      ConvLayer c;
      c.in_channels = channels;
      c.out_channels = w.size(0);
      c.kernel = w.size(2);
      c.stride = config.network.conv_strides[i];
      c.padding = 1;
      c.in_height = height;
      c.in_width = width;
      c.out_height = (height + 2 * c.padding - c.kernel) / c.stride + 1;
      c.out_width = (width + 2 * c.padding - c.kernel) / c.stride + 1;
      c.weight = values_of(w);
      c.bias = values_of(params.at(prefix + ".bias"));
      channels = c.out_channels;
      height = c.out_height;
      width = c.out_width;
      g.convs.push_back(std::move(c));
    }
  } else {
    g.input_shape = {g.observation_size};
  }
  for (size_t i = 0; i < config.network.hidden.size(); ++i)
    g.layers.push_back(dense(params, fmt::format("actor_torso.fc{}", i)));
  g.layers.push_back(dense(params, "policy_head"));
  g.output = g.discrete() ? PolicyOutput::argmax : PolicyOutput::clip;
  if (config.ppo.normalize_observations) {
    std::vector<torch::Tensor> state;
    nn::load_torch(state, checkpoint + "/normalization.pt");
    const torch::Tensor s = state.at(0).to(torch::kFloat64).contiguous();
    ppo::Normalizer normalizer(true, config.ppo.normalize_rewards, g.observation_size,
                               config.ppo.num_envs, config.ppo.clip_observations,
                               config.ppo.clip_rewards);
    normalizer.set_state(
        std::span<const double>(s.data_ptr<double>(), static_cast<size_t>(s.numel())));
    g.normalize = true;
    g.mean = normalizer.observation_moments().mean();
    g.var = normalizer.observation_moments().var();
    g.clip = config.ppo.clip_observations;
  }
}


}  // namespace gammarl::exporting
