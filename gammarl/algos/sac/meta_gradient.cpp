// The meta step's members of Sac (algos/sac/meta_gradient.hpp for the maths).
#include "gammarl/algos/sac/meta_gradient.hpp"

#include <stdexcept>

#include "gammarl/algos/sac/sac.hpp"

namespace gammarl::sac {

void Sac::meta_td_derivative(const Batch& batch, double alpha) {
  if (heads_ != 1) throw std::invalid_argument("Sac::gradient_step: the meta-gradient needs one head");
  // Step 1 has just drawn a' ~ pi(.|s'): log_prob_ holds log pi(a'|s').
  meta_dy_.resize(static_cast<size_t>(batch.size));
  for (int64_t b = 0; b < batch.size; ++b) {
    const auto k = static_cast<size_t>(b);
    meta_dy_[k] = static_cast<float>((1.0 - batch.terminated[k]) *
                                     (critic_.min_next()[k] - alpha * log_prob_[k]));
  }
}

void Sac::meta_critic_directions(int64_t B) {
  // d/dgamma grad_theta_j L_Q = -mean_b dy/dgamma grad Q_j(s, a), at theta (joined_ = [s, a]).
  const double inv_b = 1.0 / static_cast<double>(B);
  meta_critic_dir_.resize(2);
  d_q_.resize(static_cast<size_t>(B));
  for (int64_t b = 0; b < B; ++b)
    d_q_[static_cast<size_t>(b)] = static_cast<float>(-meta_dy_[static_cast<size_t>(b)] * inv_b);
  for (int j = 0; j < 2; ++j) {
    critic_.critic(j).forward(joined_.data(), B);
    critic_.critic(j).backward(joined_.data(), d_q_.data(), B, true);
    meta_critic_dir_[static_cast<size_t>(j)].assign(critic_.critic(j).gradients().begin(),
                                                    critic_.critic(j).gradients().end());
  }
}

void Sac::meta_critic_traces(double learning_rate) {
  for (int j = 0; j < 2; ++j) {  // z_j = -lr P_j (.) d/dgamma grad L_Q, P after the step
    std::vector<float>& z = meta_critic_dir_[static_cast<size_t>(j)];
    meta_keep_.resize(z.size());
    critic_.adam(j).preconditioner(meta_keep_);
    for (size_t k = 0; k < z.size(); ++k)
      z[k] = static_cast<float>(-learning_rate * meta_keep_[k] * z[k]);
  }
}

void Sac::meta_actor_direction(const float* observations, int64_t B,
                               std::span<const float> noise_pi) {
  // grad_phi D at phi, after actor_backward (joined_ = [s, a_pi], q_pi_ both twins, the actor's
  // activations step 2's): the actor's own gradients are kept and put back.
  const int64_t D = action_size_;
  const auto bh = static_cast<size_t>(B);
  const double inv_b = 1.0 / static_cast<double>(B);
  meta_keep_.assign(actor_.gradients().begin(), actor_.gradients().end());
  meta_actor_d_.assign(static_cast<size_t>(B * 2 * D), 0.0f);
  meta_da_.resize(static_cast<size_t>(B * D));
  meta_w_.resize(static_cast<size_t>(B));
  std::vector<double>& g = d_action_sum_;
  g.assign(static_cast<size_t>(B * D), 0.0);
  for (int j = 0; j < 2; ++j) {
    bool any = false;
    for (int64_t b = 0; b < B; ++b) {  // the twin the actor's loss took (as actor_backward)
      const auto k = static_cast<size_t>(b);
      const bool smaller = j == 0 ? q_pi_[k] <= q_pi_[bh + k] : q_pi_[bh + k] < q_pi_[k];
      meta_w_[k] = smaller ? static_cast<float>(inv_b) : 0.0f;
      any = any || smaller;
    }
    if (!any) continue;
    critic_.critic(j).tangent_input_gradient(joined_.data(), meta_critic_dir_[static_cast<size_t>(j)],
                                             meta_w_.data(), B, meta_da_.data(), obs_size_);
    for (size_t k = 0; k < g.size(); ++k) g[k] += meta_da_[k];
  }
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < D; ++i) {
      const auto k = static_cast<size_t>(b * D + i);
      const double a = action_[k];
      const double d_u = g[k] * (1.0 - a * a);  // u = mean + std eps, a = tanh(u)
      meta_actor_d_[static_cast<size_t>(b * 2 * D + i)] = static_cast<float>(d_u);
      meta_actor_d_[static_cast<size_t>(b * 2 * D + D + i)] =
          clamped_[k] != 0.0f ? 0.0f : static_cast<float>(d_u * std_[k] * noise_pi[k]);
    }
  actor_.backward(observations, meta_actor_d_.data(), B, true);
  meta_actor_trace_.assign(actor_.gradients().begin(), actor_.gradients().end());
  std::copy(meta_keep_.begin(), meta_keep_.end(), actor_.gradients().begin());
}

void Sac::meta_actor_trace(double learning_rate) {
  // dphi'/dgamma = lr P (.) grad_phi D, P after the actor's step.
  meta_keep_.resize(meta_actor_trace_.size());
  actor_adam_.preconditioner(meta_keep_);
  for (size_t k = 0; k < meta_actor_trace_.size(); ++k)
    meta_actor_trace_[k] = static_cast<float>(learning_rate * meta_keep_[k] * meta_actor_trace_[k]);
}

double Sac::meta_gradient(const Batch& batch, std::span<const float> noise, TwinQ& reference,
                          double alpha) {
  if (meta_actor_trace_.empty())
    throw std::logic_error("Sac::meta_gradient: no meta step before it");
  sample_actions(batch.observations.data(), batch.size, noise.data());
  actor_backward(reference, 0, batch.observations.data(), batch.size, noise, alpha, nullptr);
  double dot = 0;  // grad J' = -grad L' (J' is maximised)
  const std::span<const float> g = actor_.gradients();
  for (size_t k = 0; k < g.size(); ++k) dot -= static_cast<double>(g[k]) * meta_actor_trace_[k];
  return dot;
}

}  // namespace gammarl::sac
