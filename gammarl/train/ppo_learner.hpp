#pragma once
// PPO behind the Learner interface (part of the LibTorch half: train/torch_backend.hpp).
#include <memory>

#include "gammarl/train/learner.hpp"

namespace gammarl::train {

// make_learner for run.algo = ppo (the checks common to both learners are made there).
std::unique_ptr<Learner> make_ppo_learner(const RunConfig& config, const Space& observation_space,
                                          const Space& action_space,
                                          const discount::CriticLayout& layout,
                                          dist::Collective& ranks);

}  // namespace gammarl::train
