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
constexpr double kTau = 0.02;
constexpr double kThetaThreshold = 12 * 2 * std::numbers::pi / 360;
constexpr double kXThreshold = 2.4;
constexpr float kInf = std::numeric_limits<float>::max();
}  // namespace

CartPole::CartPole()
    : Env(Space::box({4},
                     {static_cast<float>(-2 * kXThreshold), -kInf,
                      static_cast<float>(-2 * kThetaThreshold), -kInf},
                     {static_cast<float>(2 * kXThreshold), kInf,
                      static_cast<float>(2 * kThetaThreshold), kInf}),
          Space::discrete(2), 500) {}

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
  const double force = action.index == 1 ? kForceMag : -kForceMag;
  const double cos_theta = std::cos(theta), sin_theta = std::sin(theta);
  const double temp = (force + kPoleMassLength * theta_dot * theta_dot * sin_theta) / kTotalMass;
  const double theta_acc =
      (kGravity * sin_theta - cos_theta * temp) /
      (kHalfLength * (4.0 / 3.0 - kMassPole * cos_theta * cos_theta / kTotalMass));
  const double x_acc = temp - kPoleMassLength * theta_acc * cos_theta / kTotalMass;
  x += kTau * x_dot;
  x_dot += kTau * x_acc;
  theta += kTau * theta_dot;
  theta_dot += kTau * theta_acc;
  write_observation(observation);
  StepResult result;
  result.terminated =
      x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
  result.reward = 1.0;
  return result;
}

}  // namespace gammarl::classic
