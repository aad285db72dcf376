#include "gammarl/envs/classic/cartpole.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace gammarl::classic {
namespace {
// Constants of gymnasium/envs/classic_control/cartpole.py.
constexpr double kGravity = 9.8;
constexpr double kMassCart = 1.0;
constexpr double kMassPole = 0.1;
constexpr double kTotalMass = kMassCart + kMassPole;
constexpr double kHalfLength = 0.5;
constexpr double kPoleMassLength = kMassPole * kHalfLength;
constexpr double kForceMag = 10.0;
constexpr double kThetaThreshold = 12 * 2 * std::numbers::pi / 360;
constexpr double kXThreshold = 2.4;
constexpr float kInf = std::numeric_limits<float>::max();
}  // namespace

CartPoleConfig CartPoleConfig::from_options(const Options& options) {
  OptionReader reader(options, "CartPole-v1");
  CartPoleConfig config;
  config.tau = reader.get_double("tau", config.tau, 1e-4, 1.0,
                                 "seconds per step (Gymnasium: 0.02); the pole falls in fewer steps when larger");
  config.force_noise = reader.get_double(
      "force_noise", config.force_noise, 0.0, 10.0,
      "std of Gaussian noise added to the 10 N push, as a fraction of it (0: none)");
  config.action_noise = reader.get_double(
      "action_noise", config.action_noise, 0.0, 1.0,
      "probability that a step pushes in a random direction instead of the chosen one");
  config.max_steps = reader.get_int("max_steps", config.max_steps, 1, int64_t{1} << 40,
                                    "steps per episode before it is truncated (Gymnasium: 500)");
  reader.finish();
  return config;
}

CartPole::CartPole(const CartPoleConfig& config)
    : Env(Space::box({4},
                     {static_cast<float>(-2 * kXThreshold), -kInf,
                      static_cast<float>(-2 * kThetaThreshold), -kInf},
                     {static_cast<float>(2 * kXThreshold), kInf,
                      static_cast<float>(2 * kThetaThreshold), kInf}),
          Space::discrete(2), config.max_steps),
      config_(config) {}

void CartPole::write_observation(std::span<float> observation) const {
  for (size_t i = 0; i < 4; ++i) observation[i] = static_cast<float>(state_[i]);
}

void CartPole::reset_impl(std::span<float> observation) {
  for (double& value : state_) value = rng().uniform(-0.05, 0.05);
  write_observation(observation);
}

StepResult CartPole::step_impl(const Action& action, std::span<float> observation) {
  if (action.index != 0 && action.index != 1)
    throw std::out_of_range("CartPole-v1: action must be 0 or 1");
  auto& [x, x_dot, theta, theta_dot] = state_;
  // Random numbers are drawn only when an option asks for them, so that the default run
  // keeps Gymnasium's stream (its trace) exactly.
  int64_t direction = action.index;
  if (config_.action_noise > 0 && rng().uniform() < config_.action_noise)
    direction = rng().uniform_int(2);
  double force = direction == 1 ? kForceMag : -kForceMag;
  if (config_.force_noise > 0) force += kForceMag * config_.force_noise * rng().normal();
  const double tau = config_.tau;
  const double cos_theta = std::cos(theta), sin_theta = std::sin(theta);
  const double temp = (force + kPoleMassLength * theta_dot * theta_dot * sin_theta) / kTotalMass;
  const double theta_acc =
      (kGravity * sin_theta - cos_theta * temp) /
      (kHalfLength * (4.0 / 3.0 - kMassPole * cos_theta * cos_theta / kTotalMass));
  const double x_acc = temp - kPoleMassLength * theta_acc * cos_theta / kTotalMass;
  x += tau * x_dot;
  x_dot += tau * x_acc;
  theta += tau * theta_dot;
  theta_dot += tau * theta_acc;
  write_observation(observation);
  StepResult result;
  result.terminated =
      x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
  result.reward = 1.0;
  return result;
}

}  // namespace gammarl::classic
