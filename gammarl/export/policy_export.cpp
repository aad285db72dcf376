#include "gammarl/export/policy_export.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gammarl/algos/ppo/normalization.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/nn/actor_critic.hpp"
#include "gammarl/nn/torch_io.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/run_config.hpp"

namespace gammarl::exporting {
namespace {

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

DenseLayer dense(const std::map<std::string, torch::Tensor>& params, const std::string& prefix) {
  const torch::Tensor& w = params.at(prefix + ".weight");
  DenseLayer layer;
  layer.out = w.size(0);
  layer.in = w.size(1);
  layer.weight = values_of(w);
  layer.bias = values_of(params.at(prefix + ".bias"));
  return layer;
}

// A float as a C++ literal that reads back to the same float (shortest digits).
std::string float_text(float x) {
  if (std::isinf(x)) return x > 0 ? "HUGE_VALF" : "-HUGE_VALF";
  std::string t = fmt::format("{}", x);
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t + "f";
}

}  // namespace

PolicyGraph read_policy(const std::string& run_dir) {
  const train::RunConfig config = train::load_run_folder_config(run_dir);
  if (config.algo != "ppo")
    throw UsageError(fmt::format("export covers PPO policies so far; '{}' trained {}", run_dir,
                                 config.algo));
  if (config.network.torso != "mlp")
    throw UsageError(fmt::format("export covers the mlp torso so far; '{}' has network.torso = {}",
                                 run_dir, config.network.torso));
  const auto checkpoint = train::latest_checkpoint(run_dir);
  if (!checkpoint) throw UsageError(fmt::format("run '{}' has no checkpoint yet", run_dir));
  const auto env = make_env(config.env, config.env_options);
  const Space& act = env->action_space();
  PolicyGraph g;
  g.source = *checkpoint;
  g.env = config.env;
  g.activation = config.network.activation;
  g.discrete = act.is_discrete();
  g.observation_size = env->observation_space().size();
  g.action_size = g.discrete ? act.n() : act.size();
  if (!g.discrete) {
    g.low.assign(act.low().begin(), act.low().end());
    g.high.assign(act.high().begin(), act.high().end());
  }
  // The network as the run built it: its value heads as many as its discount schedule
  // needed (they are not exported, but the checkpoint holds them).
  const int64_t heads =
      discount::critic_layout(*discount::make_controller(config.discount)).heads;
  nn::ActorCritic network(env->observation_space().shape(), g.action_size, heads, config.network,
                          !g.discrete);
  nn::load_torch(network, *checkpoint + "/model.pt");
  std::map<std::string, torch::Tensor> params;
  for (const auto& item : network->named_parameters()) params[item.key()] = item.value();
  for (size_t i = 0; i < config.network.hidden.size(); ++i)
    g.layers.push_back(dense(params, fmt::format("actor_torso.fc{}", i)));
  g.layers.push_back(dense(params, "policy_head"));
  if (config.ppo.normalize_observations) {
    std::vector<torch::Tensor> state;
    nn::load_torch(state, *checkpoint + "/normalization.pt");
    const torch::Tensor s = state.at(0).to(torch::kFloat64).contiguous();
    ppo::Normalizer normalizer(true, config.ppo.normalize_rewards, g.observation_size,
                               config.ppo.num_envs, config.ppo.clip_observations,
                               config.ppo.clip_rewards);
    normalizer.set_state(std::span<const double>(s.data_ptr<double>(), static_cast<size_t>(s.numel())));
    g.normalize = true;
    g.mean = normalizer.observation_moments().mean();
    g.var = normalizer.observation_moments().var();
    g.clip = config.ppo.clip_observations;
  }
  return g;
}

std::string header_text(const PolicyGraph& g, const std::string& ns) {
  std::string h;
  h += fmt::format(
      "#pragma once\n// A gammarl policy, exported by `gammarl export --format header` from {}\n"
      "// (environment {}). act() is the deterministic policy: {}. No allocation; needs only\n"
      "// <cmath>. Generated: edit the run, not this file.\n#include <cmath>\n\nnamespace {} {{\n\n",
      g.source, g.env,
      g.discrete ? "the index of the largest logit" : "the Gaussian's mean, clipped to the action space",
      ns);
  h += fmt::format("constexpr int kObservationSize = {};\nconstexpr int kActionSize = {};  // {}\n",
                   g.observation_size, g.action_size, g.discrete ? "actions" : "values per action");
  int64_t widest = g.observation_size;
  for (const auto& l : g.layers) widest = std::max(widest, l.out);
  h += fmt::format("constexpr int kWidest = {};\n\n", widest);
  auto array = [&](const std::string& name, const std::vector<float>& v) {
    std::vector<std::string> cells;
    cells.reserve(v.size());
    for (float x : v) cells.push_back(float_text(x));
    h += fmt::format("inline constexpr float {}[{}] = {{{}}};\n", name, v.size(), fmt::join(cells, ", "));
  };
  for (size_t l = 0; l < g.layers.size(); ++l) {
    array(fmt::format("kWeight{}", l), g.layers[l].weight);
    array(fmt::format("kBias{}", l), g.layers[l].bias);
  }
  if (!g.discrete) {
    array("kLow", g.low);
    array("kHigh", g.high);
  }
  if (g.normalize) {
    h += fmt::format("inline constexpr double kMean[{}] = {{{}}};\n", g.mean.size(), fmt::join(g.mean, ", "));
    h += fmt::format("inline constexpr double kVar[{}] = {{{}}};\n", g.var.size(), fmt::join(g.var, ", "));
  }
  h += "\nnamespace detail {\n";
  h += "inline void dense(const float* w, const float* b, int in, int out, const float* x, float* y, bool hidden) {\n"
       "  for (int o = 0; o < out; ++o) {\n"
       "    float sum = b[o];\n"
       "    for (int i = 0; i < in; ++i) sum += w[o * in + i] * x[i];\n";
  h += g.activation == "relu" ? "    y[o] = hidden ? (sum > 0.0f ? sum : 0.0f) : sum;\n"
                              : "    y[o] = hidden ? std::tanh(sum) : sum;\n";
  h += "  }\n}\n}  // namespace detail\n\n";
  h += g.discrete ? "// The action's index.\ninline int act(const float* observation) {\n"
                  : "// Writes kActionSize values into action.\ninline void act(const float* observation, float* action) {\n";
  h += "  float a[kWidest], b[kWidest];\n  for (int j = 0; j < kObservationSize; ++j) {\n";
  if (g.normalize) {
    h += fmt::format("    const double z = (observation[j] - kMean[j]) / std::sqrt(kVar[j] + 1e-8);\n"
                     "    a[j] = static_cast<float>(z < -{0} ? -{0} : z > {0} ? {0} : z);\n",
                     g.clip);
  } else {
    h += "    a[j] = observation[j];\n";
  }
  h += "  }\n";
  for (size_t l = 0; l < g.layers.size(); ++l) {
    const bool even = l % 2 == 0;
    h += fmt::format("  detail::dense(kWeight{0}, kBias{0}, {1}, {2}, {3}, {4}, {5});\n", l,
                     g.layers[l].in, g.layers[l].out, even ? "a" : "b", even ? "b" : "a",
                     l + 1 < g.layers.size() ? "true" : "false");
  }
  const char* out = g.layers.size() % 2 == 1 ? "b" : "a";
  if (g.discrete) {
    h += fmt::format("  int best = 0;\n  for (int k = 1; k < kActionSize; ++k)\n    if ({0}[k] > {0}[best]) best = k;\n  return best;\n}}\n", out);
  } else {
    h += fmt::format("  for (int j = 0; j < kActionSize; ++j)\n    action[j] = {0}[j] < kLow[j] ? kLow[j] : {0}[j] > kHigh[j] ? kHigh[j] : {0}[j];\n}}\n", out);
  }
  h += fmt::format("\n}}  // namespace {}\n", ns);
  return h;
}

}  // namespace gammarl::exporting
