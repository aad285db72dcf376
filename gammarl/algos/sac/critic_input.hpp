#pragma once
// A critic's input rows [s, a] (batch x (obs + action)), the one layout every Q network of
// SAC (the agent's twins and the probe critics) reads.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace gammarl::sac {

inline void critic_input(const float* observations, int64_t obs_size, const float* actions,
                         int64_t action_size, int64_t batch, std::vector<float>& out) {
  const int64_t width = obs_size + action_size;
  out.resize(static_cast<size_t>(batch * width));
  for (int64_t b = 0; b < batch; ++b) {
    std::copy_n(observations + b * obs_size, obs_size, out.data() + b * width);
    std::copy_n(actions + b * action_size, action_size, out.data() + b * width + obs_size);
  }
}

}  // namespace gammarl::sac
