#pragma once
// A trained policy taken out of gammarl (`gammarl export`, docs/export.md): its deterministic
// action as a function of the observation, as plain layers that another program can run
// without gammarl. read_policy() reads it from a run folder (config.toml and the latest
// checkpoint); header_export and onnx_export write it out.
//
// Covered: PPO with an mlp or cnn torso (shared or separate; discrete actions: the argmax of
// the logits; continuous: the Gaussian's mean clipped to the action space; the observation
// normalisation first), and SAC's actor (tanh of the Gaussian's mean, scaled to the bounds).
#include <cstdint>
#include <string>
#include <vector>

namespace gammarl::exporting {

struct DenseLayer {
  int64_t in = 0, out = 0;
  std::vector<float> weight;  // out x in, row-major (y = W x + b)
  std::vector<float> bias;    // out
};

// A square convolution over NCHW images with zero padding (nn::Torso's: 3x3, padding 1).
struct ConvLayer {
  int64_t in_channels = 0, out_channels = 0;
  int64_t in_height = 0, in_width = 0, out_height = 0, out_width = 0;
  int64_t kernel = 3, stride = 1, padding = 1;
  std::vector<float> weight;  // out x in x kernel x kernel
  std::vector<float> bias;    // out
  int64_t out_size() const { return out_channels * out_height * out_width; }
};

// What the last layer's outputs become.
enum class PolicyOutput {
  argmax,  // discrete: the index of the largest output (first of equals)
  clip,    // PPO, continuous: min(max(mean, low), high)
  squash,  // SAC: low + 0.5 (tanh(mean) + 1) (high - low)
};

// What the rule computes, in words (the header's comment, the ONNX model's metadata).
const char* output_rule(PolicyOutput output);

struct PolicyGraph {
  std::string source;  // the checkpoint it was read from
  std::string env;     // run.env
  std::string algo;    // run.algo
  std::string observation_space, action_space;  // Space::to_string() of the environment's
  std::vector<int64_t> input_shape;  // the network's input per observation: (C, H, W) or (size)
  std::string activation;            // "tanh" or "relu", after every layer but the last
  std::vector<ConvLayer> convs;      // first (cnn torso), their output flattened as (C, H, W)
  std::vector<DenseLayer> layers;    // the torso's dense layers, then the head
  PolicyOutput output = PolicyOutput::argmax;
  int64_t observation_size = 0, action_size = 0;  // action_size: actions (argmax) or dims
  std::vector<float> low, high;                   // continuous: the action space's bounds
  // Observation normalisation, in double: x -> clamp((x - mean) / sqrt(var + 1e-8), -clip, clip).
  bool normalize = false;
  std::vector<double> mean, var;
  double clip = 10.0;

  bool discrete() const { return output == PolicyOutput::argmax; }
  // The most values any layer's input or output holds (the buffers a forward pass needs).
  int64_t widest() const;
};

// Throws UsageError naming what is not covered or missing (the run's algo, no checkpoint).
PolicyGraph read_policy(const std::string& run_dir);

}  // namespace gammarl::exporting
