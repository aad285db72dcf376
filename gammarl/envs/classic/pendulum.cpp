#include "gammarl/envs/classic/pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gammarl::classic {
namespace {
// Constants of gymnasium/envs/classic_control/pendulum.py (g = 10, m = l = 1).
constexpr double kMaxSpeed = 8.0;
constexpr double kGravity = 10.0;
constexpr double kMass = 1.0;
constexpr double kLength = 1.0;
constexpr double kPi = std::numbers::pi;

// Python's ((x + pi) % (2 pi)) - pi: the modulo takes the sign of the divisor.
double angle_normalize(double x) {
  double m = std::fmod(x + kPi, 2 * kPi);
  if (m < 0) m += 2 * kPi;
  return m - kPi;
}
}  // namespace

PendulumConfig PendulumConfig::from_options(const Options& options) {
  OptionReader reader(options, "Pendulum-v1");
  PendulumConfig config;
  config.dt = reader.get_double("dt", config.dt, 1e-4, 1.0, "seconds per step (Gymnasium: 0.05)");
  config.max_torque =
      reader.get_double("max_torque", config.max_torque, 0.01, 100.0,
                        "bound of the torque action (Gymnasium: 2; from about 5 no swing is needed)");
  config.torque_noise = reader.get_double("torque_noise", config.torque_noise, 0.0, 100.0,
                                          "std of Gaussian noise added to the applied torque (0: none)");
  config.max_steps = reader.get_int("max_steps", config.max_steps, 1, int64_t{1} << 40,
                                    "steps per episode before it is truncated (Gymnasium: 200)");
  reader.finish();
  return config;
}

Pendulum::Pendulum(const PendulumConfig& config)
    : Env(Space::box({3}, {-1.0f, -1.0f, -8.0f}, {1.0f, 1.0f, 8.0f}),
          Space::box({1}, static_cast<float>(-config.max_torque), static_cast<float>(config.max_torque)),
          config.max_steps),
      config_(config) {}

void Pendulum::write_observation(std::span<float> observation) const {
  observation[0] = static_cast<float>(std::cos(theta_));
  observation[1] = static_cast<float>(std::sin(theta_));
  observation[2] = static_cast<float>(theta_dot_);
}

void Pendulum::reset_impl(std::span<float> observation) {
  theta_ = rng().uniform(-kPi, kPi);
  theta_dot_ = rng().uniform(-1.0, 1.0);
  write_observation(observation);
}

StepResult Pendulum::step_impl(const Action& action, std::span<float> observation) {
  // Gymnasium clips the float32 action, so u is a float32 value.
  const double max_torque = config_.max_torque, dt = config_.dt;
  const double u = static_cast<float>(
      std::clamp(static_cast<double>(action.values[0]), -max_torque, max_torque));
  // Drawn only when asked for, so that the default run keeps Gymnasium's stream exactly.
  const double applied = config_.torque_noise > 0 ? u + config_.torque_noise * rng().normal() : u;
  const double costs =
      std::pow(angle_normalize(theta_), 2) + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u;
  double new_theta_dot = theta_dot_ + (3 * kGravity / (2 * kLength) * std::sin(theta_) +
                                       3.0 / (kMass * kLength * kLength) * applied) *
                                          dt;
  new_theta_dot = std::clamp(new_theta_dot, -kMaxSpeed, kMaxSpeed);
  theta_ += new_theta_dot * dt;
  theta_dot_ = new_theta_dot;
  write_observation(observation);
  StepResult result;
  result.reward = -costs;
  return result;
}

}  // namespace gammarl::classic
