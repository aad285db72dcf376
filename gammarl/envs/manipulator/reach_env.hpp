#pragma once
// Robot-manipulator path planning in configuration space (paper 5.2), two tasks:
//   reach-episodic:   the episode ends at the goal (success), at a collision, or at the cap;
//   reach-continuing: on arrival a new goal is given at once; the episode goes on until a
//                     collision (or `steps_per_goal` steps without reaching the goal).
// Transition (seed): q' = clip(q + c * dq + w, limits), w ~ N(0, sigma^2 I), dq in [-1, 1]^n.
// Reward: on arrival one value drawn uniformly from `goal_rewards`; a collision gives
// `collision_reward` and ends the episode; otherwise `step_reward` (0: sparse, as in the
// seed), plus an optional shaping term (off by default).
// Observation (n + 9): q normalised to [-1, 1] by the joint limits, the end-effector
// position, the goal position, and goal - end effector (metres).
#include <array>
#include <vector>

#include "gammarl/core/env.hpp"
#include "gammarl/core/options.hpp"
#include "gammarl/envs/manipulator/arm_model.hpp"

namespace gammarl::manipulator {

struct ReachConfig {
  bool continuing = false;                     // the task: episodic or continuing
  double step_scale = 0.05;                    // c (rad per unit action)
  double noise_std = 0.01;                     // sigma (rad)
  double goal_tolerance = 0.05;                // eps (m): goal reached when |x_ee - x_goal| < eps
  std::vector<double> goal_rewards{1.0, 5.0};  // drawn uniformly on arrival
  double collision_reward = -1.0;
  double step_reward = 0.0;
  double shaping = 0.0;            // reward per metre of progress toward the goal (0: off)
  double goal_min_distance = 0.2;  // m, from the end effector when the goal is drawn
  int64_t max_steps = 200;         // episodic: episode cap; continuing: 0 (none)
  int64_t steps_per_goal = 1000;   // continuing: truncate after this many steps on one goal
  // Where an episode starts: "home" (every joint at 0, the arm upright, plus uniform noise of
  // +-start_noise rad per joint) or "random" (any collision-free configuration; most of
  // them lie close to the table or an obstacle, see docs/manipulator.md).
  std::string start = "home";
  double start_noise = 0.1;
  ArmSpec arm;  // the model (default: the project's arm)

  static ReachConfig from_options(const Options& options, bool continuing);
};

class ReachEnv final : public Env {
 public:
  explicit ReachEnv(const ReachConfig& config);

  std::vector<std::string> metric_names() const override {
    return {"success", "paths_created", "collision"};
  }
  void write_metrics(std::span<double> values) const override;
  // Achieved goal: the end effector (offset n); desired: the goal (n + 3); their difference
  // at n + 6. The reward as step() gives it, for any goal (HER).
  std::optional<GoalSpec> goal_spec() const override;

  // For tests: place the arm and the goal by hand (then write the observation).
  void set_state(const std::vector<double>& q, const std::array<double, 3>& goal);
  const std::vector<double>& configuration() const { return q_; }
  const std::array<double, 3>& goal() const { return goal_; }
  std::array<double, 3> end_effector() const { return arm_.end_effector(); }
  // Side and top views of the arm, the obstacles and the goal (envs/manipulator/render).
  Image render_rgb() const override;
  void write_observation(std::span<float> observation) const;

 protected:
  void reset_impl(std::span<float> observation) override;
  StepResult step_impl(const Action& action, std::span<float> observation) override;
  void save_impl(StateWriter& out) const override;
  void load_impl(StateReader& in) override;

 private:
  ReachEnv(const ReachConfig& config, const ArmModel& arm);
  void random_free_configuration(std::vector<double>& q);  // leaves the arm there
  void home_configuration(std::vector<double>& q);         // home + noise, collision-free
  void draw_goal();
  double distance_to_goal() const;

  ReachConfig config_;
  ArmModel arm_;
  std::vector<double> q_, scratch_;
  std::array<double, 3> goal_{};
  int64_t paths_created_ = 0, steps_on_goal_ = 0;
  bool success_ = false, collided_ = false;
};

}  // namespace gammarl::manipulator
