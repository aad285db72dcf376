#pragma once
// The tanh-squashed diagonal Gaussian of SAC (Haarnoja et al. 2018, appendix C):
// u ~ N(mean, std^2), a = tanh(u), and
//   log pi(a) = sum_i [ log N(u_i; mean_i, std_i) - log(1 - tanh(u_i)^2) ],
// with log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), which stays finite where
// tanh(u) rounds to +-1. SAC itself computes the same log-prob by hand (algos/sac/sac.cpp);
// this LibTorch version is its reference in tests/algos/sac/sac_test.cpp.
#include <torch/torch.h>

namespace gammarl::nn {

struct SquashedSample {
  torch::Tensor action;    // (B x D) in (-1, 1)
  torch::Tensor log_prob;  // (B)
};

// Reparameterised: u = mean + exp(log_std) * noise, with noise ~ N(0, 1) given by the
// caller (so its random stream is the caller's), differentiable in mean and log_std.
SquashedSample tanh_gaussian_sample(const torch::Tensor& mean, const torch::Tensor& log_std,
                                    const torch::Tensor& noise);

// log pi(a) of the pre-squash value u (B x D) -> (B).
torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std,
                                     const torch::Tensor& u);

}  // namespace gammarl::nn
