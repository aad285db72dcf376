#include "gammarl/export/header_export.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

namespace gammarl::exporting {
namespace {

// A float as a C++ literal that reads back to the same float (shortest digits).
std::string float_text(float x) {
  if (std::isinf(x)) return x > 0 ? "HUGE_VALF" : "-HUGE_VALF";
  std::string t = fmt::format("{}", x);
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t + "f";
}

// The layers' helpers: every convolution and every dense layer but the last is followed by
// the activation, as in gammarl's networks.
std::string helpers(const PolicyGraph& g) {
  std::string h = "namespace detail {\n";
  h += g.activation == "relu"
           ? "inline float activate(float x) { return x > 0.0f ? x : 0.0f; }\n\n"
           : "inline float activate(float x) { return std::tanh(x); }\n\n";
  h += "inline void dense(const float* w, const float* b, int in, int out, const float* x, float* y,\n"
       "                  bool hidden) {\n"
       "  for (int o = 0; o < out; ++o) {\n"
       "    float sum = b[o];\n"
       "    for (int i = 0; i < in; ++i) sum += w[o * in + i] * x[i];\n"
       "    y[o] = hidden ? activate(sum) : sum;\n"
       "  }\n"
       "}\n";
  if (!g.convs.empty())
    h += "\n// A k x k convolution over a (c_in, h, w) image with zero padding, then the activation.\n"
         "inline void conv(const float* wt, const float* b, int c_in, int h, int w, int c_out, int oh,\n"
         "                 int ow, int k, int stride, int pad, const float* x, float* y) {\n"
         "  for (int co = 0; co < c_out; ++co)\n"
         "    for (int oy = 0; oy < oh; ++oy)\n"
         "      for (int ox = 0; ox < ow; ++ox) {\n"
         "        float sum = b[co];\n"
         "        for (int ci = 0; ci < c_in; ++ci)\n"
         "          for (int ky = 0; ky < k; ++ky) {\n"
         "            const int iy = oy * stride - pad + ky;\n"
         "            if (iy < 0 || iy >= h) continue;\n"
         "            for (int kx = 0; kx < k; ++kx) {\n"
         "              const int ix = ox * stride - pad + kx;\n"
         "              if (ix < 0 || ix >= w) continue;\n"
         "              sum += wt[((co * c_in + ci) * k + ky) * k + kx] * x[(ci * h + iy) * w + ix];\n"
         "            }\n"
         "          }\n"
         "        y[(co * oh + oy) * ow + ox] = activate(sum);\n"
         "      }\n"
         "}\n";
  h += "}  // namespace detail\n\n";
  return h;
}

}  // namespace

std::string header_text(const PolicyGraph& g, const std::string& ns) {
  std::string h;
  h += fmt::format(
      "#pragma once\n// A gammarl policy, exported by `gammarl export --format header` from {}\n"
      "// ({} on {}; observations {}, actions {}).\n"
      "// act() is the deterministic policy: {}. No allocation (two stack buffers of kWidest\n"
      "// floats); needs only <cmath>. Generated: edit the run, not this file.\n"
      "#include <cmath>\n\nnamespace {} {{\n\n",
      g.source, g.algo, g.env, g.observation_space, g.action_space, output_rule(g.output), ns);
  h += fmt::format("constexpr int kObservationSize = {};\nconstexpr int kActionSize = {};  // {}\n",
                   g.observation_size, g.action_size, g.discrete() ? "actions" : "values per action");
  h += fmt::format("constexpr int kWidest = {};\n\n", g.widest());
  auto array = [&](const std::string& name, const std::vector<float>& v) {
    std::vector<std::string> cells;
    cells.reserve(v.size());
    for (float x : v) cells.push_back(float_text(x));
    h += fmt::format("inline constexpr float {}[{}] = {{{}}};\n", name, v.size(), fmt::join(cells, ", "));
  };
  for (size_t l = 0; l < g.convs.size(); ++l) {
    array(fmt::format("kConvWeight{}", l), g.convs[l].weight);
    array(fmt::format("kConvBias{}", l), g.convs[l].bias);
  }
  for (size_t l = 0; l < g.layers.size(); ++l) {
    array(fmt::format("kWeight{}", l), g.layers[l].weight);
    array(fmt::format("kBias{}", l), g.layers[l].bias);
  }
  if (!g.discrete()) {
    array("kLow", g.low);
    array("kHigh", g.high);
  }
  if (g.normalize) {
    h += fmt::format("inline constexpr double kMean[{}] = {{{}}};\n", g.mean.size(), fmt::join(g.mean, ", "));
    h += fmt::format("inline constexpr double kVar[{}] = {{{}}};\n", g.var.size(), fmt::join(g.var, ", "));
  }
  h += '\n';
  h += helpers(g);
  h += "// The network's outputs before the action rule: kActionSize logits (discrete actions)\n"
       "// or the Gaussian's means (continuous), into out.\n"
       "inline void forward(const float* observation, float* out) {\n";
  h += "  float a[kWidest], b[kWidest];\n  for (int j = 0; j < kObservationSize; ++j) {\n";
  if (g.normalize) {
    h += fmt::format("    const double z = (observation[j] - kMean[j]) / std::sqrt(kVar[j] + 1e-8);\n"
                     "    a[j] = static_cast<float>(z < -{0} ? -{0} : z > {0} ? {0} : z);\n",
                     g.clip);
  } else {
    h += "    a[j] = observation[j];\n";
  }
  h += "  }\n";
  // Layers read one buffer and write the other, in turn.
  size_t step = 0;
  auto from = [&] { return step % 2 == 0 ? "a" : "b"; };
  auto to = [&] { return step % 2 == 0 ? "b" : "a"; };
  for (size_t l = 0; l < g.convs.size(); ++l, ++step) {
    const ConvLayer& c = g.convs[l];
    h += fmt::format("  detail::conv(kConvWeight{}, kConvBias{}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {});\n",
                     l, l, c.in_channels, c.in_height, c.in_width, c.out_channels, c.out_height,
                     c.out_width, c.kernel, c.stride, c.padding, from(), to());
  }
  for (size_t l = 0; l < g.layers.size(); ++l, ++step) {
    h += fmt::format("  detail::dense(kWeight{0}, kBias{0}, {1}, {2}, {3}, {4}, {5});\n", l,
                     g.layers[l].in, g.layers[l].out, from(), to(),
                     l + 1 < g.layers.size() ? "true" : "false");
  }
  h += fmt::format("  for (int k = 0; k < kActionSize; ++k) out[k] = {}[k];\n}}\n\n", from());
  switch (g.output) {
    case PolicyOutput::argmax:
      h += "// The action's index: the largest logit (the first of equals).\n"
           "inline int act(const float* observation) {\n"
           "  float out[kActionSize];\n  forward(observation, out);\n"
           "  int best = 0;\n  for (int k = 1; k < kActionSize; ++k)\n    if (out[k] > out[best]) best = k;\n"
           "  return best;\n}\n";
      break;
    case PolicyOutput::clip:
      h += "// Writes kActionSize values into action: the means clipped to the bounds.\n"
           "inline void act(const float* observation, float* action) {\n"
           "  float out[kActionSize];\n  forward(observation, out);\n"
           "  for (int j = 0; j < kActionSize; ++j)\n"
           "    action[j] = out[j] < kLow[j] ? kLow[j] : out[j] > kHigh[j] ? kHigh[j] : out[j];\n}\n";
      break;
    case PolicyOutput::squash:
      h += "// Writes kActionSize values into action: tanh of the means, scaled to the bounds.\n"
           "inline void act(const float* observation, float* action) {\n"
           "  float out[kActionSize];\n  forward(observation, out);\n"
           "  for (int j = 0; j < kActionSize; ++j) {\n"
           "    float u = std::tanh(out[j]);\n"
           "    u = u < -1.0f ? -1.0f : u > 1.0f ? 1.0f : u;\n"
           "    action[j] = kLow[j] + 0.5f * (u + 1.0f) * (kHigh[j] - kLow[j]);\n"
           "  }\n}\n";
      break;
  }
  h += fmt::format("\n}}  // namespace {}\n", ns);
  return h;
}

}  // namespace gammarl::exporting
