// The LibTorch half's table (train/torch_backend.hpp). Linked into gammarl::nn; the
// command line loads it from libgammarl_torch.so.
#include "gammarl/train/torch_backend.hpp"

#include "gammarl/export/ppo_policy_graph.hpp"
#include "gammarl/train/ppo_learner.hpp"

namespace {

void set_threads(int64_t threads) { torch::set_num_threads(static_cast<int>(threads)); }

constexpr gammarl::train::TorchBackend kBackend{&gammarl::train::make_ppo_learner,
                                                &gammarl::exporting::read_ppo_policy,
                                                &set_threads};

}  // namespace

extern "C" __attribute__((visibility("default"))) const gammarl::train::TorchBackend*
gammarl_torch_backend() {
  return &kBackend;
}
