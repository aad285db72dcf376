// SAC's hand-written gradients against LibTorch autograd on the same weights, batch and noise.
#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/algos/sac/soft_q_probe.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gammarl/core/error.hpp"
#include "../../nn/reference_tanh_gaussian.hpp"

namespace gammarl::sac {
namespace {

// An nn::Mlp's weights as LibTorch tensors (copies), to differentiate with autograd.
struct TorchMlp {
  std::vector<torch::Tensor> weights, biases;
  bool relu = true;

  TorchMlp(const nn::Mlp& mlp, bool requires_grad, bool relu_activation) : relu(relu_activation) {
    for (size_t l = 0; l < mlp.num_layers(); ++l) {
      const nn::DenseLayer& layer = mlp.layer(l);
      weights.push_back(torch::from_blob(layer.weight, {layer.out, layer.in}).clone());
      biases.push_back(torch::from_blob(layer.bias, {layer.out}).clone());
      weights.back().set_requires_grad(requires_grad);
      biases.back().set_requires_grad(requires_grad);
    }
  }
  torch::Tensor operator()(torch::Tensor x) const {
    for (size_t l = 0; l < weights.size(); ++l) {
      x = torch::addmm(biases[l], x, weights[l].t());
      if (l + 1 < weights.size()) x = relu ? torch::relu(x) : torch::tanh(x);
    }
    return x;
  }
  // Gradients flattened in nn::Mlp's order: per layer, weight then bias.
  torch::Tensor gradients() const {
    std::vector<torch::Tensor> parts;
    for (size_t l = 0; l < weights.size(); ++l) {
      parts.push_back(weights[l].grad().flatten());
      parts.push_back(biases[l].grad().flatten());
    }
    return torch::cat(parts);
  }
  torch::Tensor parameters() const {
    std::vector<torch::Tensor> parts;
    for (size_t l = 0; l < weights.size(); ++l) {
      parts.push_back(weights[l].detach().flatten());
      parts.push_back(biases[l].detach().flatten());
    }
    return torch::cat(parts);
  }
};

torch::Tensor as_tensor(std::span<const float> values) {
  return torch::tensor(std::vector<float>(values.begin(), values.end()));
}

void expect_close(const torch::Tensor& expected, std::span<const float> actual, double tolerance,
                  const char* what) {
  ASSERT_EQ(expected.numel(), static_cast<int64_t>(actual.size())) << what;
  const torch::Tensor got = as_tensor(actual);
  const double scale = std::max(1.0, expected.abs().max().item<double>());
  const double error = (expected - got).abs().max().item<double>();
  EXPECT_LT(error, tolerance * scale) << what << ": largest difference " << error;
}

// A batch of B transitions with standard-normal observations and rewards, actions in
// (-0.9, 0.9), terminated where `terminal(b)` says.
template <typename Terminal>
Batch random_batch(Rng& rng, int64_t B, int64_t O, int64_t D, Terminal terminal) {
  Batch batch;
  batch.resize(B, O, D);
  for (float& x : batch.observations) x = static_cast<float>(rng.normal());
  for (float& x : batch.next_observations) x = static_cast<float>(rng.normal());
  for (float& x : batch.actions) x = static_cast<float>(rng.uniform(-0.9, 0.9));
  for (float& x : batch.rewards) x = static_cast<float>(rng.normal());
  for (int64_t b = 0; b < B; ++b) batch.terminated[static_cast<size_t>(b)] = terminal(b) ? 1.0f : 0.0f;
  return batch;
}

class SacGradients : public ::testing::TestWithParam<bool> {};

// One gradient step with two critic heads, on a hand-made batch with a terminated and a
// live transition, log_std clamped for some outputs: critic, actor and temperature
// gradients, the losses, A(g) and the Polyak update must equal LibTorch's.
// Small networks, a temperature away from 1, some raw log-stds clamped (log_std_max 0 clamps
// the positive ones of the initial network), a Polyak step that shows.
SacConfig small_config(bool relu) {
  SacConfig config;
  config.hidden = {8, 8};
  config.relu = relu;
  config.init_alpha = 0.3;
  config.log_std_max = 0.0;
  config.tau = 0.1;
  config.buffer_size = 10;
  return config;
}

TEST_P(SacGradients, MatchLibTorchAutograd) {
  const bool relu = GetParam();
  const SacConfig config = small_config(relu);
  const int64_t O = 3, D = 2, B = 6, H = 2;
  Sac sac(config, Space::box({O}, -10.0f, 10.0f), Space::box({D}, -1.0f, 1.0f), H, 7);

  Rng rng(11);
  const Batch batch = random_batch(rng, B, O, D, [](int64_t b) { return b % 3 == 0; });
  std::vector<float> noise_next(static_cast<size_t>(B * D)), noise_pi(noise_next.size());
  for (float& x : noise_next) x = static_cast<float>(rng.normal());
  for (float& x : noise_pi) x = static_cast<float>(rng.normal());
  const std::vector<double> gammas{0.9, 0.99};

  const TorchMlp actor(sac.actor(), true, relu);
  const TorchMlp critic0(sac.critic(0), true, relu), critic1(sac.critic(1), true, relu);
  const TorchMlp target0(sac.target(0), false, relu), target1(sac.target(1), false, relu);
  const double alpha = sac.alpha();

  const StepStats stats = sac.gradient_step(batch, noise_next, noise_pi, gammas, 1e-3);

  const torch::Tensor s = as_tensor(batch.observations).view({B, O});
  const torch::Tensor s2 = as_tensor(batch.next_observations).view({B, O});
  const torch::Tensor a = as_tensor(batch.actions).view({B, D});
  const torch::Tensor r = as_tensor(batch.rewards).view({B, 1});
  const torch::Tensor d = as_tensor(batch.terminated).view({B, 1});
  const torch::Tensor g = torch::tensor({0.9f, 0.99f}).view({1, H});
  auto policy = [&](const TorchMlp& net, const torch::Tensor& obs, const torch::Tensor& noise) {
    const torch::Tensor out = net(obs);
    const torch::Tensor mean = out.slice(1, 0, D);
    const torch::Tensor log_std =
        torch::clamp(out.slice(1, D, 2 * D), config.log_std_min, config.log_std_max);
    const torch::Tensor u = mean + log_std.exp() * noise;
    return std::make_pair(torch::tanh(u), nn::tanh_gaussian_log_prob(mean, log_std, u));
  };

  // Critics.
  torch::Tensor y;
  {
    torch::NoGradGuard no_grad;
    const auto [a2, log_prob2] = policy(actor, s2, as_tensor(noise_next).view({B, D}));
    const torch::Tensor x2 = torch::cat({s2, a2}, 1);
    const torch::Tensor q_next = torch::min(target0(x2), target1(x2));
    y = r + g * (1 - d) * (q_next - alpha * log_prob2.view({B, 1}));
  }
  const torch::Tensor x = torch::cat({s, a}, 1);
  const torch::Tensor q0 = critic0(x), q1 = critic1(x);
  const torch::Tensor critic_loss = 0.5 * ((q0 - y).pow(2).sum() + (q1 - y).pow(2).sum()) / B;
  critic_loss.backward();
  EXPECT_NEAR(stats.critic_loss, critic_loss.item<double>(), 1e-4);
  expect_close(critic0.gradients(), sac.critic(0).gradients(), 1e-4, "critic 1 gradient");
  expect_close(critic1.gradients(), sac.critic(1).gradients(), 1e-4, "critic 2 gradient");
  EXPECT_NEAR(stats.measurement.td_error_sq,
              (q0.slice(1, 0, 1) - y.slice(1, 0, 1)).pow(2).mean().item<double>(), 1e-4);

  // Actor, through the critics as updated in this step.
  const TorchMlp updated0(sac.critic(0), false, relu), updated1(sac.critic(1), false, relu);
  const auto [a_pi, log_prob] = policy(actor, s, as_tensor(noise_pi).view({B, D}));
  const torch::Tensor x_pi = torch::cat({s, a_pi}, 1);
  const torch::Tensor q_pi0 = updated0(x_pi), q_pi1 = updated1(x_pi);
  const torch::Tensor min_q_pi = torch::min(q_pi0, q_pi1);
  const torch::Tensor actor_loss = (alpha * log_prob - min_q_pi.select(1, 0)).mean();
  actor_loss.backward();
  EXPECT_NEAR(stats.actor_loss, actor_loss.item<double>(), 1e-4);
  expect_close(actor.gradients(), sac.actor().gradients(), 1e-4, "actor gradient");
  const double alpha_gradient = -(log_prob.mean().item<double>() - 2.0);  // target entropy -2
  EXPECT_NEAR(sac.log_alpha_gradient(), alpha_gradient, 1e-4);
  EXPECT_NEAR(stats.entropy, -log_prob.mean().item<double>(), 1e-4);

  // A(g_h) = mean [min_j Q_j,h(s, a) - (min_j Q_j,h(s, a_pi) - alpha log pi)], both Q from the
  // critics before this step's update (one network state; issue 34).
  torch::Tensor advantage, mixed;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor v_before =
        torch::min(critic0(x_pi), critic1(x_pi)) - alpha * log_prob.view({B, 1});
    advantage = (torch::min(q0, q1) - v_before).mean(0);
    // What the old code measured: V from the updated critics. The test tells the two apart.
    mixed = (torch::min(q0, q1) - (min_q_pi - alpha * log_prob.view({B, 1}))).mean(0);
  }
  ASSERT_EQ(stats.measurement.advantage.size(), 2u);
  EXPECT_NEAR(stats.measurement.advantage[0], advantage[0].item<double>(), 1e-4);
  EXPECT_NEAR(stats.measurement.advantage[1], advantage[1].item<double>(), 1e-4);
  EXPECT_GT((advantage - mixed).abs().max().item<double>(), 1e-3);

  // Polyak: target <- (1 - tau) target + tau critic.
  const torch::Tensor expected_target = 0.9 * target0.parameters() + 0.1 * updated0.parameters();
  expect_close(expected_target, sac.target(0).parameters(), 1e-5, "target critic");
}

// The probes' A(gamma_p) reads Q(s, a) and V(s) from one network state, the twins before
// this step's update; their TD loss is that of their own targets at their own discount.
TEST(SoftQProbes, AdvantageFromTheTwinsBeforeTheirUpdate) {
  SacConfig config;
  config.hidden = {8, 8};
  const int64_t O = 3, D = 2, B = 6, P = 2;
  SoftQProbes probes(O, D, config, P, 5);
  Rng rng(13);
  const Batch batch = random_batch(rng, B, O, D, [](int64_t b) { return b == 2; });
  std::vector<float> next_actions(static_cast<size_t>(B * D)), actions(next_actions.size());
  std::vector<float> next_log_probs(static_cast<size_t>(B)), log_probs(next_log_probs.size());
  for (float& x : next_actions) x = static_cast<float>(rng.uniform(-0.9, 0.9));
  for (float& x : actions) x = static_cast<float>(rng.uniform(-0.9, 0.9));
  for (float& x : next_log_probs) x = static_cast<float>(rng.normal());
  for (float& x : log_probs) x = static_cast<float>(rng.normal());
  PolicySamples pi{next_actions, next_log_probs, actions, log_probs, 0.2};
  const std::vector<double> gammas{0.5, 0.99};
  std::vector<TorchMlp> twins, targets;
  for (int64_t p = 0; p < P; ++p)
    for (int j = 0; j < 2; ++j) {
      twins.emplace_back(probes.probe(p).critic(j), false, true);
      targets.emplace_back(probes.probe(p).target(j), false, true);
    }

  const ProbeStepStats stats = probes.step(batch, pi, gammas, 1e-3);

  torch::NoGradGuard no_grad;
  const torch::Tensor s = as_tensor(batch.observations).view({B, O});
  const torch::Tensor s2 = as_tensor(batch.next_observations).view({B, O});
  const torch::Tensor x = torch::cat({s, as_tensor(batch.actions).view({B, D})}, 1);
  const torch::Tensor x_pi = torch::cat({s, as_tensor(actions).view({B, D})}, 1);
  const torch::Tensor x2 = torch::cat({s2, as_tensor(next_actions).view({B, D})}, 1);
  const torch::Tensor r = as_tensor(batch.rewards).view({B, 1});
  const torch::Tensor d = as_tensor(batch.terminated).view({B, 1});
  const torch::Tensor lp = as_tensor(log_probs).view({B, 1});
  const torch::Tensor lp2 = as_tensor(next_log_probs).view({B, 1});
  ASSERT_EQ(stats.measurement.advantage.size(), 2u);
  double loss = 0;
  for (int64_t p = 0; p < P; ++p) {
    const TorchMlp &q0 = twins[static_cast<size_t>(2 * p)], &q1 = twins[static_cast<size_t>(2 * p + 1)];
    const torch::Tensor y =
        r + gammas[static_cast<size_t>(p)] * (1 - d) *
                (torch::min(targets[static_cast<size_t>(2 * p)](x2),
                            targets[static_cast<size_t>(2 * p + 1)](x2)) -
                 0.2 * lp2);
    loss += (0.5 * ((q0(x) - y).pow(2).sum() + (q1(x) - y).pow(2).sum()) / B).item<double>();
    const double expected =
        (torch::min(q0(x), q1(x)) - (torch::min(q0(x_pi), q1(x_pi)) - 0.2 * lp)).mean().item<double>();
    EXPECT_NEAR(stats.measurement.advantage[static_cast<size_t>(p)], expected, 1e-4) << "probe " << p;
    // V from the updated twins (the old code) gives another number: the test tells them apart.
    const TorchMlp u0(probes.probe(p).critic(0), false, true), u1(probes.probe(p).critic(1), false, true);
    const double mixed =
        (torch::min(q0(x), q1(x)) - (torch::min(u0(x_pi), u1(x_pi)) - 0.2 * lp)).mean().item<double>();
    EXPECT_GT(std::abs(expected - mixed), 1e-3) << "probe " << p;
  }
  EXPECT_NEAR(stats.critic_loss, loss, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Activations, SacGradients, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "relu" : "tanh"; });

// --- The one-step meta-gradient of the discount (algos/sac/meta_gradient.hpp) ---

// An nn::Mlp as float64 tensors: leaves (requires_grad) or values to be replaced.
struct Net64 {
  std::vector<torch::Tensor> params;  // per layer: weight, bias (nn::Mlp's order)
  bool relu = true;
  Net64(const nn::Mlp& mlp, bool leaves, bool relu_activation) : relu(relu_activation) {
    for (size_t l = 0; l < mlp.num_layers(); ++l) {
      const nn::DenseLayer& layer = mlp.layer(l);
      params.push_back(torch::from_blob(layer.weight, {layer.out, layer.in}).to(torch::kFloat64));
      params.push_back(torch::from_blob(layer.bias, {layer.out}).to(torch::kFloat64));
      if (leaves)
        for (size_t k = params.size() - 2; k < params.size(); ++k) params[k].set_requires_grad(true);
    }
  }
  torch::Tensor operator()(torch::Tensor x) const {
    for (size_t l = 0; 2 * l < params.size(); ++l) {
      x = torch::addmm(params[2 * l + 1], x, params[2 * l].t());
      if (2 * l + 2 < params.size()) x = relu ? torch::relu(x) : torch::tanh(x);
    }
    return x;
  }
  // post with the modelled step's derivative: post + D - D.detach(), D = -lr P (.) grad.
  static Net64 stepped(Net64 post, const std::vector<torch::Tensor>& grads,
                       const std::vector<float>& precond, double lr) {
    int64_t offset = 0;
    for (size_t k = 0; k < post.params.size(); ++k) {
      const int64_t n = grads[k].numel();
      const torch::Tensor p = torch::tensor(std::vector<float>(precond.begin() + offset,
                                                               precond.begin() + offset + n),
                                            torch::kFloat64)
                                  .view(grads[k].sizes());
      const torch::Tensor d = -lr * p * grads[k];
      post.params[k] = post.params[k] + d - d.detach();
      offset += n;
    }
    return post;
  }
};

struct MetaDropped {
  bool entropy_in_dy = false;  // the alpha log pi(a'|s') part of dy/dgamma
  bool log_std_path = false;   // the actor trace's path through log std
};

class SacMetaGradient : public ::testing::TestWithParam<bool> {};

// The reference differentiates, with autograd, the modelled steps: the critics'
// theta_j(gamma) = theta_j' - lr P_j (.) grad L_Q(theta, gamma) (straight-through: values at
// the real theta_j'), the actor's phi(gamma) = phi' - lr P_phi (.) grad L_pi(phi, theta(gamma)),
// and J'(phi(gamma)) on a second batch through the reference critic.
TEST_P(SacMetaGradient, MatchesAutogradThroughTheModelledSteps) {
  const bool relu = GetParam();
  const SacConfig config = small_config(relu);
  const int64_t O = 3, D = 2, B = 6;
  Sac sac(config, Space::box({O}, -10.0f, 10.0f), Space::box({D}, -1.0f, 1.0f), 1, 7, 1);
  Rng rng(13);
  const Batch batch = random_batch(rng, B, O, D, [](int64_t b) { return b % 4 == 1; });
  const Batch next = random_batch(rng, B, O, D, [](int64_t) { return false; });
  auto normal = [&] {
    std::vector<float> v(static_cast<size_t>(B * D));
    for (float& x : v) x = static_cast<float>(rng.normal());
    return v;
  };
  const std::vector<float> noise_next = normal(), noise_pi = normal(), noise_meta = normal();
  const double gamma0 = 0.93, lr = 3e-3;
  const Net64 actor0(sac.actor(), true, relu);
  const Net64 critic0[2] = {Net64(sac.critic(0), true, relu), Net64(sac.critic(1), true, relu)};
  const Net64 target[2] = {Net64(sac.target(0), false, relu), Net64(sac.target(1), false, relu)};
  const double alpha0 = sac.alpha();
  sac.gradient_step(batch, noise_next, noise_pi, {gamma0}, lr, true);
  const double alpha1 = sac.alpha();
  TwinQ& reference_critic = sac.probes()->probe(0);
  const double ours = sac.meta_gradient(next, noise_meta, reference_critic, alpha1);

  auto precond = [](const nn::Adam& adam) {
    std::vector<float> p(adam.exp_avg().size());
    adam.preconditioner(p);
    return p;
  };
  const auto f64 = torch::kFloat64;
  auto t64 = [&](const std::vector<float>& v, int64_t cols) {
    return torch::tensor(v, f64).view({static_cast<int64_t>(v.size()) / cols, cols});
  };
  const torch::Tensor s = t64(batch.observations, O), s2 = t64(batch.next_observations, O);
  const torch::Tensor a = t64(batch.actions, D), r = t64(batch.rewards, 1);
  const torch::Tensor done = t64(batch.terminated, 1);
  auto policy = [&](const Net64& net, const torch::Tensor& obs, const std::vector<float>& noise,
                    bool detach_std) {
    const torch::Tensor out = net(obs);
    const torch::Tensor mean = out.slice(1, 0, D);
    torch::Tensor log_std =
        torch::clamp(out.slice(1, D, 2 * D), config.log_std_min, config.log_std_max);
    if (detach_std) log_std = log_std.detach();
    const torch::Tensor u = mean + log_std.exp() * t64(noise, D);
    return std::make_pair(torch::tanh(u), nn::tanh_gaussian_log_prob(mean, log_std, u));
  };
  auto reference = [&](MetaDropped dropped) {
    const torch::Tensor gamma = torch::tensor(gamma0, f64).requires_grad_(true);
    torch::Tensor soft_next, entropy_next;
    {
      torch::NoGradGuard ng;
      const auto [a2, lp2] = policy(actor0, s2, noise_next, false);
      const torch::Tensor x2 = torch::cat({s2, a2}, 1);
      soft_next = torch::min(target[0](x2), target[1](x2));
      entropy_next = alpha0 * lp2.view({B, 1});
    }
    const torch::Tensor y =
        dropped.entropy_in_dy
            ? r + (1 - done) * (gamma * soft_next - gamma0 * entropy_next)
            : r + gamma * (1 - done) * (soft_next - entropy_next);
    const torch::Tensor x = torch::cat({s, a}, 1);
    std::vector<Net64> critics;
    for (int j = 0; j < 2; ++j) {
      const torch::Tensor loss = 0.5 * (critic0[j](x) - y).pow(2).mean();
      const auto g = torch::autograd::grad({loss}, critic0[j].params, {}, true, true);
      critics.push_back(Net64::stepped(Net64(sac.critic(j), false, relu), g,
                                       precond(sac.critic_adam(j)), lr));
    }
    const auto [a_pi, lp] = policy(actor0, s, noise_pi, dropped.log_std_path);
    const torch::Tensor x_pi = torch::cat({s, a_pi}, 1);
    const torch::Tensor actor_loss =
        (alpha0 * lp - torch::min(critics[0](x_pi), critics[1](x_pi)).select(1, 0)).mean();
    const auto g_phi = torch::autograd::grad({actor_loss}, actor0.params, {}, true, true);
    const Net64 actor1 =
        Net64::stepped(Net64(sac.actor(), false, relu), g_phi, precond(sac.actor_adam()), lr);
    const Net64 q_ref[2] = {Net64(reference_critic.critic(0), false, relu),
                            Net64(reference_critic.critic(1), false, relu)};
    const auto [a3, lp3] = policy(actor1, t64(next.observations, O), noise_meta, false);
    const torch::Tensor x3 = torch::cat({t64(next.observations, O), a3}, 1);
    const torch::Tensor j_meta =
        (torch::min(q_ref[0](x3), q_ref[1](x3)).select(1, 0) - alpha1 * lp3).mean();
    return torch::autograd::grad({j_meta}, {gamma})[0].item<double>();
  };
  const double full = reference({});
  const double tolerance = 1e-3 * std::abs(full) + 1e-9;
  EXPECT_NEAR(ours, full, tolerance);
  EXPECT_GT(std::abs(full), 1e-7) << "a meta-gradient of zero checks nothing";
  EXPECT_GT(std::abs(reference({true, false}) - full), 10 * tolerance) << "entropy in dy/dgamma";
  EXPECT_GT(std::abs(reference({false, true}) - full), 10 * tolerance) << "log-std path";
}

INSTANTIATE_TEST_SUITE_P(Activations, SacMetaGradient, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "relu" : "tanh"; });

// The agent's critic and every probe measure A(gamma) through this one function. By hand:
// alpha 0.5; sample 0 (log pi -1): V = 0.5 + 0.5, 1 + 0.5 -> A = 0, 0.5; sample 1 (log pi 0):
// V = 1, 1 -> A = 2, 3. Means 1 and 1.75; differences -0.5, -1 -> se sqrt(0.125 / 2) = 0.25.
TEST(TwinQ, SoftAdvantageMeasurementByHand) {
  const std::vector<float> q_taken = {1, 2, 3, 4}, q_pi = {0.5f, 1, 1, 1}, log_pi = {-1, 0};
  const discount::Measurement m = soft_advantage_measurement(q_taken, q_pi, log_pi, 0.5, {0.5, 0.9});
  EXPECT_EQ(m.gammas, (std::vector<double>{0.5, 0.9}));
  ASSERT_EQ(m.advantage.size(), 2u);
  EXPECT_DOUBLE_EQ(m.advantage[0], 1.0);
  EXPECT_DOUBLE_EQ(m.advantage[1], 1.75);
  EXPECT_DOUBLE_EQ(m.moments.mean_lo(), 1.0);
  EXPECT_DOUBLE_EQ(m.moments.se_of_difference(), 0.25);
  const discount::Measurement one =
      soft_advantage_measurement({q_taken.data(), 2}, {q_pi.data(), 2}, log_pi, 0.5, {0.5});
  EXPECT_DOUBLE_EQ(one.advantage[0], 0.5);  // one critic, rows (1, 0.5) and (2, 1): A = 0, 1
  EXPECT_EQ(one.moments.n, 0);
}

// The twins' TD step: a Polyak step with tau = 1 makes the targets the critics; fit() lowers
// the loss on a fixed batch and reports twin 0's squared error only when asked.
TEST(TwinQ, FitLowersTheLossAndPolyakCopiesAtTauOne) {
  Rng init(7);
  TwinQ q(3, {8}, 2, nn::Activation::relu, init);
  const std::vector<float> joined = {0.1f, -0.2f, 0.3f, 0.5f, 0.4f, -0.1f};
  const std::vector<float> y = {1, -1, 0.5f, 2};
  std::vector<float> taken;
  TwinQ::FitSums first, without_td;
  q.fit(joined.data(), 2, y, 1e-2, first, true, taken);
  EXPECT_GT(first.td_error_sq, 0.0);
  q.fit(joined.data(), 2, y, 1e-2, without_td, false, taken);
  EXPECT_EQ(without_td.td_error_sq, 0.0);
  for (int k = 0; k < 50; ++k) {
    TwinQ::FitSums s;
    q.fit(joined.data(), 2, y, 1e-2, s, true, taken);
  }
  TwinQ::FitSums last;
  q.fit(joined.data(), 2, y, 1e-2, last, true, taken);
  EXPECT_LT(last.loss, 0.5 * first.loss);
  EXPECT_NE(q.target(0).parameters()[0], q.critic(0).parameters()[0]);
  q.polyak(1.0);
  for (int j = 0; j < 2; ++j)
    EXPECT_TRUE(std::equal(q.target(j).parameters().begin(), q.target(j).parameters().end(),
                           q.critic(j).parameters().begin()));
}

TEST(Sac, ActionsStayInTheEnvironmentsBounds) {
  SacConfig config;
  config.hidden = {8};
  config.buffer_size = 10;
  Sac sac(config, Space::box({3}, -1.0f, 1.0f), Space::box({1}, -2.0f, 2.0f), 1, 3);
  const std::vector<float> squashed{-1.0f, 0.0f, 1.0f, 0.5f};
  std::vector<float> env_actions(4);
  sac.to_env_actions(squashed, env_actions);
  EXPECT_FLOAT_EQ(env_actions[0], -2.0f);
  EXPECT_FLOAT_EQ(env_actions[1], 0.0f);
  EXPECT_FLOAT_EQ(env_actions[2], 2.0f);
  EXPECT_FLOAT_EQ(env_actions[3], 1.0f);
}

TEST(Sac, RejectsADiscreteActionSpaceAndBadSettings) {
  SacConfig config;
  EXPECT_THROW(Sac(config, Space::box({3}, -1.0f, 1.0f), Space::discrete(4), 1, 1), UsageError);
  config.tau = 0.0;
  EXPECT_THROW(validate(config), UsageError);
  config = {};
  config.batch_size = 0;
  EXPECT_THROW(validate(config), UsageError);
}

}  // namespace
}  // namespace gammarl::sac
