#pragma once
// PPO's one-step meta-gradient of the discount (discount/meta_gradient.hpp; docs/discount.md,
// "meta"): dJ'/dgamma = grad_theta J'(theta_{k+1}) . z_k, measured at update k+1 for the inner
// update k -> k+1.
//
// The trace z_k = dtheta_{k+1}/dgamma. PPO's update is E epochs of M minibatch Adam steps with
// clipping; it is modelled, for the derivative only, as S steps (the minibatch steps taken)
// along the gradient of the whole rollout's loss at theta_k, preconditioned by Adam's
// denominator after the update:
//   theta_{k+1} ~ theta_k - lr S P (.) grad_theta L(theta_k, gamma),  P = 1 / (sqrt(v_hat) + eps)
//   z_k = -lr S P (.) d/dgamma grad_theta L(theta_k, gamma).
// At theta_k every ratio is 1 and every value equals its old value, so neither clip acts and
//   d/dgamma grad L = -mean_i[dAhat_i/dgamma grad log pi(a_i|s_i)] - c_v mean_i[dR_i/dgamma grad V(s_i)],
// one backward pass (the entropy does not depend on gamma). Kept: the advantages' and returns'
// dependence on gamma through GAE (dA/dgamma below) and through the advantage normalisation
// (over the whole rollout, where PPO normalises per minibatch). Dropped: how theta moves
// within the update (the Hessian terms of later minibatch steps), Adam's momentum and its
// denominator's own dependence on gamma, the gradient-norm clip, and the trace's history
// (Xu et al.'s mu = 0: z keeps only the last update). The agent's value function does not take
// gamma as an input (docs/discount.md says why), so dV/dgamma = 0.
//
// The meta-objective J'(theta) = mean_i[A'_i log pi_theta(a_i|s_i)] on the next rollout, A' the
// GAE advantages at the reference discount gamma' of a critic trained at gamma' (a probe
// critic), evaluated at theta_{k+1}, where the rollout was collected, so its gradient is the
// policy gradient there. tests/algos/ppo/meta_gradient_test.cpp checks the whole product
// against LibTorch autograd through the modelled step.
#include <span>

#include "gammarl/algos/ppo/gae.hpp"

namespace gammarl::ppo {

// dA_t/dgamma of compute_gae's advantages (A: its output), with V independent of gamma:
//   dA_t = (1 - terminated_t) V(s_{t+1}) + (1 - ended_t) lambda (A_{t+1} + gamma dA_{t+1}).
// dR_t/dgamma = dA_t/dgamma (R = A + V).
void gae_gamma_derivative(const GaeInput& in, double gamma, double lambda,
                          std::span<const float> advantages, std::span<float> d_advantages);

// d/dgamma of (A - mean) / (std + 1e-8) (std unbiased, over all of `advantages`), given dA.
void normalized_derivative(std::span<const float> advantages, std::span<const float> d_advantages,
                           std::span<float> out);

}  // namespace gammarl::ppo
