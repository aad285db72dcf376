#include "gammarl/export/policy_graph.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "gammarl/train/run_config.hpp"
#include "gammarl/train/torch_backend.hpp"

namespace gammarl::exporting {
namespace {

// SAC's actor (sac::Sac's nn::Mlp): its outputs are the D means, then the D log-stds, which
// the deterministic action does not use, so the head keeps its first D rows.
void read_sac(const train::RunConfig& config, const std::string& checkpoint, const Env& env,
              int64_t heads, PolicyGraph& g) {
  const sac::SacConfig c = sac::for_acting(config.sac);
  sac::Sac sac(c, env.observation_space(), env.action_space(), heads, config.seed, 0, std::nullopt);
  sac.load(checkpoint, /*with_replay=*/false);
  g.activation = c.relu ? "relu" : "tanh";
  g.input_shape = {g.observation_size};
  const nn::Mlp& actor = sac.actor();
  for (size_t l = 0; l < actor.num_layers(); ++l) {
    const nn::DenseLayer& src = actor.layer(l);
    const int64_t out = l + 1 == actor.num_layers() ? g.action_size : src.out;
    DenseLayer layer;
    layer.in = src.in;
    layer.out = out;
    layer.weight.assign(src.weight, src.weight + out * src.in);
    layer.bias.assign(src.bias, src.bias + out);
    g.layers.push_back(std::move(layer));
  }
  g.output = PolicyOutput::squash;
}

}  // namespace

const char* output_rule(PolicyOutput output) {
  switch (output) {
    case PolicyOutput::argmax: return "the index of the largest logit";
    case PolicyOutput::clip: return "the Gaussian's mean, clipped to the action space";
    case PolicyOutput::squash: return "low + 0.5 (tanh(mean) + 1) (high - low): the squashed mean, scaled to the action space";
  }
  return "";
}

int64_t PolicyGraph::widest() const {
  int64_t widest = observation_size;
  for (const auto& c : convs) widest = std::max(widest, c.out_size());
  for (const auto& l : layers) widest = std::max(widest, l.out);
  return widest;
}

PolicyGraph read_policy(const std::string& run_dir) {
  const train::RunConfig config = train::load_run_folder_config(run_dir);
  if (config.algo != "ppo" && config.algo != "sac")
    throw UsageError(fmt::format("export covers ppo and sac policies; '{}' trained {}", run_dir,
                                 config.algo));
  const auto checkpoint = train::latest_checkpoint(run_dir);
  if (!checkpoint) throw UsageError(fmt::format("run '{}' has no checkpoint yet", run_dir));
  const auto env = make_env(config.env, config.env_options);
  const Space& act = env->action_space();
  PolicyGraph g;
  g.source = *checkpoint;
  g.env = config.env;
  g.algo = config.algo;
  g.observation_space = env->observation_space().to_string();
  g.action_space = act.to_string();
  g.observation_size = env->observation_space().size();
  g.action_size = act.is_discrete() ? act.n() : act.size();
  g.output = act.is_discrete() ? PolicyOutput::argmax : PolicyOutput::clip;
  if (!act.is_discrete()) {
    g.low.assign(act.low().begin(), act.low().end());
    g.high.assign(act.high().begin(), act.high().end());
  }
  // The networks as the run built them: as many value heads as its discount schedule needed
  // (they are not exported, but the checkpoint holds them).
  const int64_t heads =
      discount::critic_layout(*discount::make_controller(config.discount)).heads;
  if (config.algo == "ppo")
    train::torch_backend().read_ppo_policy(config, *checkpoint, *env, heads, g);
  else
    read_sac(config, *checkpoint, *env, heads, g);
  return g;
}

}  // namespace gammarl::exporting
