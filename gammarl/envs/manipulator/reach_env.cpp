#include "gammarl/envs/manipulator/reach_env.hpp"

#include "gammarl/envs/manipulator/render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gammarl/core/error.hpp"

namespace gammarl::manipulator {
namespace {

constexpr int kMaxTries = 10000;  // random configurations tried before giving up

Space reach_observation_space(int joints) {
  std::vector<float> low(static_cast<size_t>(joints), -1.0f),
      high(static_cast<size_t>(joints), 1.0f);
  for (int i = 0; i < 9; ++i) {
    low.push_back(-3.0f);  // positions and differences in metres: an arm of ~1.2 m reach
    high.push_back(3.0f);
  }
  return Space::box({joints + 9}, low, high);
}

}  // namespace

ReachConfig ReachConfig::from_options(const Options& options, bool continuing) {
  const char* owner = continuing ? "reach-continuing" : "reach-episodic";
  OptionReader r(options, owner);
  ReachConfig c;
  c.continuing = continuing;
  c.step_scale = r.get_double("step_scale", c.step_scale, 1e-6, 1.0,
                              "c: joint change per unit action, rad");
  c.noise_std = r.get_double("noise_std", c.noise_std, 0.0, 1.0,
                             "sigma of the Gaussian joint noise per step, rad");
  c.goal_tolerance = r.get_double("goal_tolerance", c.goal_tolerance, 1e-4, 1.0,
                                  "distance from the goal that reaches it, m");
  c.goal_rewards = r.get_number_list("goal_rewards", c.goal_rewards,
                                      "a goal's reward, drawn uniformly from these");
  c.collision_reward = r.get_double("collision_reward", c.collision_reward, -1e6, 1e6,
                                    "reward of a collision (it ends the episode)");
  c.step_reward = r.get_double("step_reward", c.step_reward, -1e6, 1e6,
                               "reward of every other step (0: sparse)");
  c.shaping = r.get_double("shaping", c.shaping, 0.0, 1e6,
                           "reward per metre of progress towards the goal (0: the seed's sparse reward)");
  c.goal_min_distance = r.get_double("goal_min_distance", c.goal_min_distance, 0.0, 2.0,
                                     "least distance of a new goal from the end effector, m");
  c.max_steps = r.get_int("max_steps", continuing ? 0 : c.max_steps, 0, int64_t{1} << 40,
                          "episode cap in steps (0: none)");
  c.steps_per_goal = r.get_int("steps_per_goal", c.steps_per_goal, 1, int64_t{1} << 40,
                               "continuing: steps without reaching a goal before truncation");
  c.start = r.get_choice("start", c.start, {"home", "random"},
                         "home (upright, plus start_noise) or a random collision-free configuration");
  c.start_noise = r.get_double("start_noise", c.start_noise, 0.0, 3.2,
                               "home start: uniform noise per joint, +- rad");
  c.arm.mjcf_path = r.get_string("model", "", "an MJCF or URDF file of the arm (empty: the project's 6-DOF arm)");
  c.arm.end_effector_site = r.get_string("end_effector_site", c.arm.end_effector_site,
                                         "site (or body) of the model that is the end effector");
  const std::string joints = r.get_string("joints", "", "comma-separated joints to actuate (empty: the six joints of the project's arm)");
  if (!joints.empty()) {
    c.arm.joints.clear();
    for (size_t start = 0; start <= joints.size();) {
      const size_t comma = std::min(joints.find(',', start), joints.size());
      c.arm.joints.push_back(joints.substr(start, comma - start));
      start = comma + 1;
    }
  }
  r.finish();
  return c;
}

ReachEnv::ReachEnv(const ReachConfig& config) : ReachEnv(config, ArmModel(config.arm)) {}

ReachEnv::ReachEnv(const ReachConfig& config, const ArmModel& arm)
    : Env(reach_observation_space(arm.joints()), Space::box({arm.joints()}, -1.0f, 1.0f),
          config.max_steps),
      config_(config),
      arm_(arm) {
  if (config_.goal_rewards.empty())
    throw UsageError("reach: goal_rewards needs at least one value");
  q_.assign(static_cast<size_t>(arm_.joints()), 0.0);
  scratch_ = q_;
}

void ReachEnv::random_free_configuration(std::vector<double>& q) {
  for (int attempt = 0; attempt < kMaxTries; ++attempt) {
    for (int j = 0; j < arm_.joints(); ++j)
      q[j] = rng().uniform(arm_.lower_limit(j), arm_.upper_limit(j));
    arm_.set_configuration(q);
    if (!arm_.in_collision()) return;
  }
  throw std::runtime_error(
      fmt::format("reach: no collision-free configuration in {} random tries", kMaxTries));
}

void ReachEnv::home_configuration(std::vector<double>& q) {
  for (int attempt = 0; attempt < kMaxTries; ++attempt) {
    for (int j = 0; j < arm_.joints(); ++j)
      q[j] = std::clamp(
          config_.start_noise > 0 ? rng().uniform(-config_.start_noise, config_.start_noise) : 0.0,
          arm_.lower_limit(j), arm_.upper_limit(j));
    arm_.set_configuration(q);
    if (!arm_.in_collision()) return;
  }
  throw std::runtime_error(
      fmt::format("reach: the home configuration (+-{} rad) collides in {} random tries",
                  config_.start_noise, kMaxTries));
}

void ReachEnv::draw_goal() {
  // A goal is the end effector of a random collision-free configuration, far enough away.
  const std::array<double, 3> from = arm_.end_effector();
  for (int attempt = 0; attempt < kMaxTries; ++attempt) {
    random_free_configuration(scratch_);
    const auto p = arm_.end_effector();
    if (std::hypot(p[0] - from[0], p[1] - from[1], p[2] - from[2]) >= config_.goal_min_distance) {
      goal_ = p;
      arm_.set_configuration(q_);  // back to the arm's real configuration
      return;
    }
  }
  throw std::runtime_error("reach: no goal at the minimum distance in random tries");
}

double ReachEnv::distance_to_goal() const {
  const auto p = arm_.end_effector();
  return std::hypot(p[0] - goal_[0], p[1] - goal_[1], p[2] - goal_[2]);
}

void ReachEnv::write_observation(std::span<float> obs) const {
  const int n = arm_.joints();
  for (int j = 0; j < n; ++j) {
    const double low = arm_.lower_limit(j), high = arm_.upper_limit(j);
    obs[j] = static_cast<float>(std::clamp(2.0 * (q_[j] - low) / (high - low) - 1.0, -1.0, 1.0));
  }
  const auto p = arm_.end_effector();
  for (int i = 0; i < 3; ++i) {
    obs[n + i] = static_cast<float>(p[i]);
    obs[n + 3 + i] = static_cast<float>(goal_[i]);
    obs[n + 6 + i] = static_cast<float>(goal_[i] - p[i]);
  }
}

void ReachEnv::reset_impl(std::span<float> observation) {
  if (config_.start == "home")
    home_configuration(q_);
  else
    random_free_configuration(q_);
  draw_goal();
  paths_created_ = steps_on_goal_ = 0;
  success_ = collided_ = false;
  write_observation(observation);
}

StepResult ReachEnv::step_impl(const Action& action, std::span<float> observation) {
  const double before = distance_to_goal();
  for (int j = 0; j < arm_.joints(); ++j) {
    const double dq = std::clamp(static_cast<double>(action.values[j]), -1.0, 1.0);
    const double noise = config_.noise_std > 0 ? config_.noise_std * rng().normal() : 0.0;
    q_[j] = std::clamp(q_[j] + config_.step_scale * dq + noise, arm_.lower_limit(j),
                       arm_.upper_limit(j));
  }
  arm_.set_configuration(q_);
  ++steps_on_goal_;
  StepResult result;
  if (arm_.in_collision()) {
    collided_ = true;
    result.reward = config_.collision_reward;
    result.terminated = true;
    result.failure = true;
  } else if (distance_to_goal() < config_.goal_tolerance) {
    result.reward =
        config_.goal_rewards[rng().uniform_int(static_cast<uint32_t>(config_.goal_rewards.size()))];
    ++paths_created_;
    if (config_.continuing) {
      draw_goal();
      steps_on_goal_ = 0;
    } else {
      success_ = true;
      result.terminated = true;
    }
  } else {
    result.reward = config_.step_reward + config_.shaping * (before - distance_to_goal());
    result.truncated = config_.continuing && steps_on_goal_ >= config_.steps_per_goal;
  }
  write_observation(observation);
  return result;
}

std::optional<GoalSpec> ReachEnv::goal_spec() const {
  GoalSpec g;
  const int n = arm_.joints();
  g.dim = 3;
  g.achieved = n;
  g.desired = n + 3;
  g.difference = n + 6;
  g.tolerance = config_.goal_tolerance;
  g.success_rewards = config_.goal_rewards;
  g.failure_reward = config_.collision_reward;
  g.step_reward = config_.step_reward;
  g.shaping = config_.shaping;
  g.success_terminates = !config_.continuing;
  return g;
}

void ReachEnv::set_state(const std::vector<double>& q, const std::array<double, 3>& goal) {
  if (q.size() != q_.size()) throw std::invalid_argument("reach: wrong number of joint values");
  q_ = q;
  goal_ = goal;
  arm_.set_configuration(q_);
}

void ReachEnv::write_metrics(std::span<double> values) const {
  values[0] = success_ ? 1.0 : 0.0;
  values[1] = static_cast<double>(paths_created_);
  values[2] = collided_ ? 1.0 : 0.0;
}

void ReachEnv::save_impl(StateWriter& out) const {
  out.write_vector(q_);
  out.write(goal_);
  out.write(paths_created_);
  out.write(steps_on_goal_);
  out.write(success_);
  out.write(collided_);
}

void ReachEnv::load_impl(StateReader& in) {
  q_ = in.read_vector<double>();
  goal_ = in.read<std::array<double, 3>>();
  paths_created_ = in.read<int64_t>();
  steps_on_goal_ = in.read<int64_t>();
  success_ = in.read<bool>();
  collided_ = in.read<bool>();
  arm_.set_configuration(q_);
}

Image ReachEnv::render_rgb() const {
  ArmModel pose(arm_);  // its own kinematics data, placed where the episode is
  pose.set_configuration(q_);
  return render_reach(pose, goal_, config_.goal_tolerance);
}

}  // namespace gammarl::manipulator
