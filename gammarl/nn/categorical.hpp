#pragma once
// The Categorical distribution over logits (LibTorch has no torch.distributions in C++).
// Sampling uses gammarl's Rng, not LibTorch's generator, so a run's action stream is part
// of its checkpointed state and identical on every machine.
#include <torch/torch.h>

#include <span>

#include "gammarl/core/rng.hpp"

namespace gammarl::nn {

// log pi(a | s) for each row: logits (B x A), actions (B) int64 -> (B).
torch::Tensor categorical_log_prob(const torch::Tensor& logits, const torch::Tensor& actions);
// Entropy of each row: (B x A) -> (B).
torch::Tensor categorical_entropy(const torch::Tensor& logits);
// Draws one action per row by inverse CDF and writes it with its log-probability.
// `greedy` takes the most likely action instead (evaluation).
void categorical_sample(const torch::Tensor& logits, Rng& rng, std::span<int64_t> actions,
                        std::span<float> log_probs, bool greedy = false);
// The same from raw logits (rows x n, row-major).
void categorical_sample(const float* logits, int64_t rows, int64_t n, Rng& rng,
                        std::span<int64_t> actions, std::span<float> log_probs,
                        bool greedy = false);

}  // namespace gammarl::nn
