#pragma once
// Pendulum-v1 with Gymnasium 1.0's exact dynamics: torque clipped to [-2, 2], angular
// velocity clipped to [-8, 8], reward -(angle^2 + 0.1 theta_dot^2 + 0.001 u^2), never
// terminal, truncation at 200 steps. Observation (cos theta, sin theta, theta_dot).
//
// The options (at Gymnasium's values by default: then the trace is Gymnasium's) make the
// variants of the gamma benchmark (docs/gamma-benchmark.md): the time step, the motor's
// strength (a strong one lifts the pendulum without swinging it) and noise on the torque.
#include "gammarl/core/env.hpp"
#include "gammarl/core/options.hpp"

namespace gammarl::classic {

struct PendulumConfig {
  double dt = 0.05;           // seconds per step
  double max_torque = 2.0;    // the action's bound
  double torque_noise = 0.0;  // std of Gaussian noise on the applied torque, in N m
  int64_t max_steps = 200;    // truncation

  static PendulumConfig from_options(const Options& options);
};

class Pendulum final : public Env {
 public:
  explicit Pendulum(const PendulumConfig& config = {});
  double theta() const { return theta_; }
  double theta_dot() const { return theta_dot_; }
  void set_state(double theta, double theta_dot) {
    theta_ = theta;
    theta_dot_ = theta_dot;
  }

 protected:
  void reset_impl(std::span<float> observation) override;
  StepResult step_impl(const Action& action, std::span<float> observation) override;
  void save_impl(StateWriter& out) const override {
    out.write(theta_);
    out.write(theta_dot_);
  }
  void load_impl(StateReader& in) override {
    theta_ = in.read<double>();
    theta_dot_ = in.read<double>();
  }

 private:
  void write_observation(std::span<float> observation) const;
  PendulumConfig config_;
  double theta_ = 0.0, theta_dot_ = 0.0;
};

}  // namespace gammarl::classic
