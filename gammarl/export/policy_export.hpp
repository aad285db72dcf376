#pragma once
// A trained policy taken out of gammarl (`gammarl export`, docs/export.md): its deterministic
// action as a function of the observation, in a form another program can run without
// gammarl. What is read: the run's config and latest checkpoint (model.pt, normalization.pt).
//
// Covered so far: PPO with an mlp torso (shared or separate), discrete actions (the argmax of
// the logits) and continuous ones (the Gaussian's mean clipped to the action space), with the
// observation normalisation applied first. Not yet: the cnn torso (Tetris), SAC's actor, ONNX.
#include <cstdint>
#include <string>
#include <vector>

namespace gammarl::exporting {

struct DenseLayer {
  int64_t in = 0, out = 0;
  std::vector<float> weight;  // out x in, row-major (y = W x + b)
  std::vector<float> bias;    // out
};

struct PolicyGraph {
  std::string source;        // the checkpoint it was read from
  std::string env;           // run.env
  std::string activation;    // "tanh" or "relu", after every hidden layer
  std::vector<DenseLayer> layers;  // the actor's torso, then its head (no activation after it)
  bool discrete = true;      // argmax over the head's outputs; else clip(mean, low, high)
  int64_t observation_size = 0, action_size = 0;  // action_size: actions (discrete) or dims
  std::vector<float> low, high;                   // continuous: the action space's bounds
  // Observation normalisation: x -> clamp((x - mean) / sqrt(var + 1e-8), -clip, clip).
  bool normalize = false;
  std::vector<double> mean, var;
  double clip = 10.0;
};

// Throws UsageError naming what is not covered (the run's algo or torso).
PolicyGraph read_policy(const std::string& run_dir);

// A self-contained C++17 header: the weights as arrays and `act()`, no allocation, no
// dependency beyond <cmath>; everything in `namespace_name`.
std::string header_text(const PolicyGraph& graph, const std::string& namespace_name);

}  // namespace gammarl::exporting
