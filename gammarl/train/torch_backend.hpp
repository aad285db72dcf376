#pragma once
// The half of gammarl that needs LibTorch (PPO's networks and checkpoints), behind one table
// of functions, so that what does not need it (SAC, the trainer, sweeps, reports, the
// environments) runs without loading it: LibTorch takes ~0.6 s to load and initialise, most
// of a short SAC run's start-up (docs/architecture.md, "Loading LibTorch on demand").
//
// A program linked with gammarl::nn has the table built in. The command line is not: its
// library holds the LibTorch-free half, and torch_backend() loads libgammarl_torch.so (found
// beside that library) the first time a PPO learner or a PPO policy's export asks for it.
#include <cstdint>
#include <memory>
#include <string>

#include "gammarl/discount/controller.hpp"
#include "gammarl/dist/collective.hpp"

namespace gammarl {
class Env;
class Space;
}  // namespace gammarl

namespace gammarl::exporting {
struct PolicyGraph;
}

namespace gammarl::train {

class Learner;
struct RunConfig;

struct TorchBackend {
  // train::make_learner for run.algo = ppo (its arguments' meaning is there).
  std::unique_ptr<Learner> (*make_ppo_learner)(const RunConfig& config,
                                               const Space& observation_space,
                                               const Space& action_space,
                                               const discount::CriticLayout& layout,
                                               dist::Collective& ranks);
  // exporting::read_policy's PPO part: the actor of the checkpoint `checkpoint` into g.
  void (*read_ppo_policy)(const RunConfig& config, const std::string& checkpoint,
                          const Env& env, int64_t heads, exporting::PolicyGraph& g);
  // LibTorch's intra-op threads (nn::configure_runtime's count, once it is known).
  void (*set_threads)(int64_t threads);
};

// The table, loading LibTorch's half on first use. Throws std::runtime_error naming the
// library it looked for when it cannot be loaded.
const TorchBackend& torch_backend();

}  // namespace gammarl::train

// The LibTorch half defines `extern "C" const TorchBackend* gammarl_torch_backend()`
// (train/torch_backend.cpp): linked into gammarl::nn, exported by libgammarl_torch.so.
