// PPO's one-step meta-gradient of the discount (algos/ppo/meta_gradient.hpp) against LibTorch
// autograd through the modelled inner step: theta(gamma) = theta_1 + D(gamma) - D(gamma0),
// D(gamma) = -lr S P (.) grad_theta L(theta_0, gamma) on the first rollout (GAE, advantage
// normalisation and the PPO loss written in torch, gamma a leaf), then
// dJ'/dgamma = d/dgamma [grad J'(theta_1) . D(gamma)] on the second rollout. Variants with a
// term dropped (the value loss's, the normalisation's scale) must land outside the tolerance,
// so the check can fail.
#include "gammarl/algos/ppo/meta_gradient.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/nn/torch_io.hpp"

namespace gammarl::ppo {
namespace {

namespace fs = std::filesystem;
using torch::Tensor;

// A rollout and the parameters it was collected with, kept for the reference.
struct Kept {
  std::vector<float> obs, rewards, last_obs, finals;
  std::vector<uint8_t> terminated, ended;
  std::vector<int64_t> truncated_rows, actions;
  std::vector<float> samples;  // a Gaussian policy's (T N x D)
  int64_t T = 0, N = 0;
  explicit Kept(const Ppo& ppo) {
    const RolloutView r = ppo.rollout();
    T = r.steps, N = r.envs;
    obs.assign(r.observations.begin(), r.observations.end());
    rewards.assign(r.rewards.begin(), r.rewards.end());
    last_obs.assign(r.last_observations.begin(), r.last_observations.end());
    finals.assign(r.truncated_finals.begin(), r.truncated_finals.end());
    terminated.assign(r.terminated.begin(), r.terminated.end());
    ended.assign(r.ended.begin(), r.ended.end());
    truncated_rows.assign(r.truncated_rows.begin(), r.truncated_rows.end());
    actions.assign(ppo.actions().begin(), ppo.actions().end());
    samples.assign(ppo.continuous_actions().begin(), ppo.continuous_actions().end());
  }
  RolloutView view() const {
    return {T, N, obs, rewards, terminated, ended, truncated_rows, finals, last_obs};
  }
  Tensor obs_tensor(int64_t obs_size) const {
    return torch::from_blob(const_cast<float*>(obs.data()), {T * N, obs_size}, torch::kFloat32)
        .to(torch::kFloat64);
  }
  Tensor action_tensor() const {
    return torch::from_blob(const_cast<int64_t*>(actions.data()), {T * N}, torch::kInt64).clone();
  }
  // log pi(a|s) of the rollout's actions and the mean entropy, from the network's output:
  // softmax over `out` (2 actions), or a Gaussian with means `out` and the network's log-std.
  std::pair<Tensor, Tensor> log_prob_and_entropy(const Tensor& out, const nn::ActorCritic& net) const {
    if (samples.empty()) {
      const Tensor logp_all = torch::log_softmax(out, -1);
      return {logp_all.gather(1, action_tensor().unsqueeze(1)).squeeze(1),
              -(logp_all.exp() * logp_all).sum(-1).mean()};
    }
    const Tensor log_std = net->log_std();
    const Tensor a = torch::from_blob(const_cast<float*>(samples.data()), out.sizes(), torch::kFloat32)
                         .to(torch::kFloat64);
    const double half_log_2pi = 0.5 * std::log(2 * M_PI);
    const Tensor logp =
        (-(a - out).pow(2) / (2 * (2 * log_std).exp()) - log_std - half_log_2pi).sum(-1);
    return {logp, (0.5 + half_log_2pi + log_std).sum()};
  }
};

nn::ActorCritic load_net(const std::string& dir, int64_t obs_size, const nn::NetworkConfig& net,
                         int64_t outputs, bool gaussian) {
  nn::ActorCritic m(std::vector<int64_t>{obs_size}, outputs, int64_t{1}, net, gaussian);
  nn::load_torch(m, dir + "/model.pt");
  m->to(torch::kFloat64);
  return m;
}

std::vector<float> column(const Tensor& t) {
  const Tensor c = t.to(torch::kFloat32).contiguous();
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

struct Dropped {
  bool value = false;       // the value loss's dR/dgamma term
  bool norm_scale = false;  // the normalisation's d std/dgamma term
};

// d/dgamma [v . D(gamma)] at gamma0, v = grad J'(theta_1) on rollout 1 with advantages A'.
double reference(const std::string& dir0, const std::string& dir1, const Kept& r0,
                 const Kept& r1, const std::vector<float>& meta_adv, const nn::NetworkConfig& net,
                 const PpoConfig& c, double gamma0, double lr, int64_t steps, Dropped dropped) {
  const int64_t O = static_cast<int64_t>(r0.obs.size()) / (r0.T * r0.N), B = r0.T * r0.N;
  // v: the policy gradient of J' at theta_1 on rollout 1.
  const bool gaussian = !r0.samples.empty();
  const int64_t outputs = gaussian ? static_cast<int64_t>(r0.samples.size()) / B : 2;
  nn::ActorCritic net1 = load_net(dir1, O, net, outputs, gaussian);
  const auto out1 = net1->forward(r1.obs_tensor(O));
  const Tensor logp1 = r1.log_prob_and_entropy(out1.logits, net1).first;
  const Tensor a_meta = torch::tensor(meta_adv, torch::kFloat64);
  const Tensor j = (a_meta * logp1).mean();
  std::vector<Tensor> v = torch::autograd::grad({j}, net1->parameters(), {}, false, false, true);
  const std::vector<Tensor> params1 = net1->parameters();
  for (size_t k = 0; k < v.size(); ++k)  // the value head takes no part in J'
    if (!v[k].defined()) v[k] = torch::zeros_like(params1[k]);

  // The loss on rollout 0 at theta_0 as a function of gamma.
  nn::ActorCritic net0 = load_net(dir0, O, net, outputs, gaussian);
  const Tensor gamma = torch::tensor(gamma0, torch::kFloat64).requires_grad_(true);
  const Tensor obs0 = r0.obs_tensor(O);
  const auto out0 = net0->forward(obs0);
  std::vector<float> values, next_values(static_cast<size_t>(B)), last, finals;
  {
    torch::NoGradGuard ng;
    values = column(out0.values.squeeze(1));
    last = column(net0->values(torch::from_blob(const_cast<float*>(r0.last_obs.data()),
                                                {r0.N, O}, torch::kFloat32)
                                   .to(torch::kFloat64))
                      .squeeze(1));
    if (!r0.finals.empty())
      finals = column(net0->values(torch::from_blob(const_cast<float*>(r0.finals.data()),
                                                    {static_cast<int64_t>(r0.finals.size()) / O, O},
                                                    torch::kFloat32)
                                       .to(torch::kFloat64))
                          .squeeze(1));
  }
  assemble_next_values(r0.view(), {values, last, finals}, next_values);
  std::vector<Tensor> adv(static_cast<size_t>(B));
  for (int64_t i = 0; i < r0.N; ++i) {
    Tensor next = torch::zeros({}, torch::kFloat64);
    for (int64_t t = r0.T - 1; t >= 0; --t) {
      const int64_t k = t * r0.N + i;
      Tensor delta = r0.rewards[k] - values[k] +
                     (r0.terminated[k] ? torch::zeros({}, torch::kFloat64) : gamma * next_values[k]);
      Tensor a = r0.ended[k] ? delta : delta + gamma * c.gae_lambda * next;
      adv[static_cast<size_t>(k)] = a;
      next = a;
    }
  }
  const Tensor advantages = torch::stack(adv);
  const Tensor returns = advantages + torch::tensor(values, torch::kFloat64);
  Tensor std = advantages.std();
  if (dropped.norm_scale) std = std.detach();
  const Tensor normalized = (advantages - advantages.mean()) / (std + 1e-8);
  const auto [logp, entropy] = r0.log_prob_and_entropy(out0.logits, net0);
  const Tensor ratio = torch::exp(logp - logp.detach());
  const Tensor policy = -torch::min(ratio * normalized,
                                    torch::clamp(ratio, 1 - c.clip, 1 + c.clip) * normalized)
                             .mean();
  const Tensor value_target = dropped.value ? returns.detach() : returns;
  const Tensor value = 0.5 * (out0.values.squeeze(1) - value_target).pow(2).mean();
  const Tensor loss = policy + c.value_coef * value - c.entropy_coef * entropy;
  const std::vector<Tensor> g =
      torch::autograd::grad({loss}, net0->parameters(), {}, true, true);

  // P from Adam's state after update 0 (optimizer_fast.pt of dir1: exp_avg, exp_avg_sq, step).
  std::vector<Tensor> adam;
  nn::load_torch(adam, dir1 + "/optimizer_fast.pt");
  const double bias2 = 1.0 - std::pow(0.999, static_cast<double>(adam[2].item<int64_t>()));
  const Tensor p = 1.0 / (adam[1].to(torch::kFloat64).sqrt() / std::sqrt(bias2) + c.adam_eps);
  Tensor s = torch::zeros({}, torch::kFloat64);
  int64_t offset = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    const int64_t n = g[k].numel();
    const Tensor d = -lr * static_cast<double>(steps) * p.slice(0, offset, offset + n) *
                     g[k].reshape({n});
    s = s + (v[k].reshape({n}).detach() * d).sum();
    offset += n;
  }
  return torch::autograd::grad({s}, {gamma})[0].item<double>();
}

// env: CartPole-v1 (categorical policy) or Pendulum-v1 (Gaussian).
void expect_matches_autograd(bool shared, const std::string& env_name = "CartPole-v1") {
  torch::manual_seed(0);
  nn::NetworkConfig net;
  net.hidden = {16, 16};
  net.shared = shared;
  PpoConfig c;
  c.num_envs = 2;
  c.rollout_steps = 32;
  c.epochs = 2;
  c.minibatches = 2;
  const double gamma = 0.93, lr = 3e-3;
  const auto env = make_env(env_name);
  VectorEnv envs([&](int64_t) { return make_env(env_name); }, c.num_envs, 1);
  envs.reset(5);
  Ppo ppo(c, net, env->observation_space(), env->action_space(), 1, 9);
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("gammarl_meta_ppo_{}_{}", shared, env_name);
  fs::remove_all(dir);
  fs::create_directories(dir / "0");
  fs::create_directories(dir / "1");
  Rng rng(4);
  auto random_advantages = [&] {
    std::vector<float> a(static_cast<size_t>(c.num_envs * c.rollout_steps));
    for (float& x : a) x = static_cast<float>(rng.normal());
    return a;
  };
  ppo.collect(envs, [](const EpisodeRecord&, int64_t) {});
  const Kept r0(ppo);
  ppo.save((dir / "0").string());
  const auto m0 = ppo.update({gamma}, lr, 0, random_advantages());
  EXPECT_FALSE(m0.measurement.meta_gradient.has_value()) << "no trace before the first update";
  ppo.save((dir / "1").string());
  ppo.collect(envs, [](const EpisodeRecord&, int64_t) {});
  const Kept r1(ppo);
  const std::vector<float> meta = random_advantages();
  const auto m1 = ppo.update({gamma}, lr, 0, meta);
  ASSERT_TRUE(m1.measurement.meta_gradient.has_value());
  const double ours = *m1.measurement.meta_gradient;
  const int64_t steps = c.epochs * c.minibatches;
  auto ref = [&](Dropped d) {
    return reference((dir / "0").string(), (dir / "1").string(), r0, r1, meta, net, c, gamma, lr,
                     steps, d);
  };
  const double full = ref({});
  // Ours is float32 against float64 autograd: measured within 1e-6 relative (2026-12-24).
  const double tolerance = 1e-4 * std::abs(full) + 1e-9;
  EXPECT_NEAR(ours, full, tolerance) << "shared " << shared << " " << env_name;
  // The check has power: dropping a term moves the reference well outside the tolerance.
  EXPECT_GT(std::abs(ref({false, true}) - full), 10 * tolerance) << "normalisation scale";
  if (shared) {
    EXPECT_GT(std::abs(ref({true, false}) - full), 10 * tolerance) << "value term";
  }
  // The trace is checkpointed: a fresh learner loaded from the second checkpoint has it.
  ppo.save((dir / "1").string());
  Ppo fresh(c, net, env->observation_space(), env->action_space(), 1, 9);
  fresh.load((dir / "1").string());
  EXPECT_EQ(fresh.meta_trace(), ppo.meta_trace());
  fs::remove_all(dir);
}

TEST(PpoMetaGradient, MatchesAutogradThroughTheModelledStepSeparateNetworks) {
  expect_matches_autograd(false);
}

TEST(PpoMetaGradient, MatchesAutogradThroughTheModelledStepSharedTorso) {
  expect_matches_autograd(true);
}

// dA/dgamma by hand on a 3-step episode: A2 = r2 - V2 (terminal), A1 = r1 + g V2 - V1 + g l A2.
TEST(PpoMetaGradient, MatchesAutogradForAGaussianPolicy) {
  expect_matches_autograd(false, "Pendulum-v1");
  expect_matches_autograd(true, "Pendulum-v1");
}

TEST(PpoMetaGradient, GaeDerivativeByHand) {
  const std::vector<float> r{1, 2, 3}, v{0.5f, 0.25f, 2}, nv{0.25f, 2, 9};
  const std::vector<uint8_t> term{0, 0, 1}, ended{0, 0, 1};
  const GaeInput in{3, 1, r, v, nv, term, ended};
  std::vector<float> a(3), ret(3), da(3);
  const double g = 0.9, l = 0.8;
  compute_gae(in, g, l, a, ret);
  gae_gamma_derivative(in, g, l, a, da);
  EXPECT_FLOAT_EQ(da[2], 0.0f);                       // terminal: no bootstrap, no carry
  EXPECT_FLOAT_EQ(da[1], 2.0f + l * (a[2] + g * 0));  // V(s3) + lambda A3
  EXPECT_NEAR(da[0], 0.25 + l * (a[1] + g * da[1]), 1e-5);
}

}  // namespace
}  // namespace gammarl::ppo
