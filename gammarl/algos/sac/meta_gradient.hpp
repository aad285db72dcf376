#pragma once
// SAC's one-step meta-gradient of the discount (discount/meta_gradient.hpp; docs/discount.md,
// "meta"), measured in the iteration's first gradient step (Sac::gradient_step with meta =
// true, then Sac::meta_gradient on another batch). The pieces are Sac's private members,
// defined in algos/sac/meta_gradient.cpp.
//
// gamma reaches the actor only through the critics' TD targets,
//   y = r + gamma (1 - d) (min_j Q'_j(s', a') - alpha log pi(a'|s')),   dy/dgamma = y's soft next value.
// Each inner Adam step is modelled, for the derivative only, as SGD preconditioned by Adam's
// denominator after the step (P = 1 / (sqrt(v_hat) + eps)); momentum, the denominator's own
// dependence on gamma and the trace's history are dropped.
//   critics: z_j = dtheta_j'/dgamma = -lr P_j (.) d/dgamma grad L_Q = lr P_j (.) mean_b[dy/dgamma grad Q_j(s, a)]
//   actor:   dphi'/dgamma = -lr P_phi (.) d/dgamma grad L_pi(phi, theta') = lr P_phi (.) grad_phi D(phi),
//            D(phi) = mean_b grad_theta Q_j*(s, a_pi(phi)) . z_j*   (j*: the twin the actor's loss took),
// the directional derivative of the updated twins along their trace, differentiated with
// respect to the action (nn::Mlp::tangent_input_gradient) and back through the
// reparameterised actor (its mean and, where not clamped, its log-std);
//   dJ'/dgamma = grad_phi J'(phi') . dphi'/dgamma,  J' = mean_b[min_j Q^ref_j(s, a_pi) - alpha log pi(a_pi|s)]
// on a freshly sampled batch, Q^ref the probe critic trained at the reference discount.
// tests/algos/sac/sac_test.cpp (SacMetaGradient) checks it against LibTorch autograd through
// the modelled steps.
