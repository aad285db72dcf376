#pragma once
// read_policy's PPO part (in the LibTorch half: PPO's checkpoints are LibTorch archives).
#include <cstdint>
#include <string>

namespace gammarl {
class Env;
}
namespace gammarl::train {
struct RunConfig;
}

namespace gammarl::exporting {

struct PolicyGraph;

// nn::ActorCritic's actor torso (convolutions, dense layers) and policy head from the
// checkpoint folder `checkpoint`, with the observation normalisation its run kept, into g
// (whose spaces read_policy has filled).
void read_ppo_policy(const train::RunConfig& config, const std::string& checkpoint,
                     const Env& env, int64_t heads, PolicyGraph& g);

}  // namespace gammarl::exporting
