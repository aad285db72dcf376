#include "gammarl/core/env_checker.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace gammarl {

Action random_action(const Space& space, Rng& rng, std::span<float> values) {
  if (space.is_discrete())
    return Action::discrete(rng.uniform_int(static_cast<uint32_t>(space.n())));
  for (int64_t i = 0; i < space.size(); ++i) {
    const double low = std::max<double>(space.low()[i], -1e3),
                 high = std::min<double>(space.high()[i], 1e3);
    values[i] = static_cast<float>(rng.uniform(low, high));
  }
  return Action::continuous(values.first(static_cast<size_t>(space.size())));
}

namespace {

struct Trace {
  std::vector<float> observations;
  std::vector<double> rewards;
  std::vector<uint8_t> ends;
};

Trace run(Env& env, const EnvCheckOptions& options, uint64_t seed,
          std::vector<std::string>& problems) {
  const Space& obs_space = env.observation_space();
  std::vector<float> obs(static_cast<size_t>(obs_space.size()));
  std::vector<float> action_values(static_cast<size_t>(env.action_space().size()));
  std::vector<double> metrics(env.metric_names().size());
  Rng action_rng(options.seed ^ 0xA5A5A5A5ULL);  // same actions whatever the env seed
  Trace trace;
  auto report = [&](const std::string& problem) {
    if (problems.size() < 20) problems.push_back(problem);
  };
  env.reset(seed, obs);
  if (!obs_space.contains(obs)) report("observation after reset is outside the observation space");
  trace.observations.insert(trace.observations.end(), obs.begin(), obs.end());
  for (int64_t t = 0; t < options.steps; ++t) {
    const Action action = random_action(env.action_space(), action_rng, action_values);
    const StepResult result = env.step(action, obs);
    if (!obs_space.contains(obs))
      report(fmt::format("step {}: observation outside the observation space", t));
    if (!std::isfinite(result.reward))
      report(fmt::format("step {}: reward {} is not finite", t, result.reward));
    if (result.terminated && result.truncated)
      report(fmt::format("step {}: both terminated and truncated", t));
    const bool at_cap =
        env.max_episode_steps() > 0 && env.episode_steps() >= env.max_episode_steps();
    if (at_cap && !result.terminated && !result.truncated)
      report(fmt::format("step {}: not truncated at the episode cap {}", t, env.max_episode_steps()));
    trace.observations.insert(trace.observations.end(), obs.begin(), obs.end());
    trace.rewards.push_back(result.reward);
    trace.ends.push_back(static_cast<uint8_t>(result.terminated + 2 * result.truncated));
    if (result.terminated || result.truncated) {
      env.write_metrics(metrics);
      for (double m : metrics)
        if (!std::isfinite(m)) report("episode metric is not finite");
      bool refused = false;
      try {
        env.step(action, obs);
      } catch (const std::logic_error&) {
        refused = true;
      }
      if (!refused) report("step() after the episode ended was not refused");
      env.reset(std::nullopt, obs);
      if (!obs_space.contains(obs))
        report("observation after auto-reset is outside the observation space");
    }
  }
  return trace;
}

// Saves the state mid-episode, then continues the original and a fresh copy loaded from the
// save with the same actions: both must produce the same observations and rewards.
void check_save_load(const std::function<std::unique_ptr<Env>()>& make,
                     const EnvCheckOptions& options, std::vector<std::string>& problems) {
  auto original = make();
  auto copy = make();
  const size_t obs_size = static_cast<size_t>(original->observation_space().size());
  std::vector<float> obs(obs_size), copy_obs(obs_size),
      values(static_cast<size_t>(original->action_space().size()));
  Rng action_rng(options.seed);
  original->reset(options.seed, obs);
  for (int t = 0; t < 7 && !original->episode_over(); ++t)
    original->step(random_action(original->action_space(), action_rng, values), obs);
  if (original->episode_over()) original->reset(std::nullopt, obs);
  StateWriter writer;
  original->save_state(writer);
  StateReader reader(writer.data());
  copy->load_state(reader);
  if (!reader.done()) problems.push_back("load_state() did not read all that save_state() wrote");
  for (int t = 0; t < 200; ++t) {
    const Action action = random_action(original->action_space(), action_rng, values);
    const StepResult a = original->step(action, obs);
    const StepResult b = copy->step(action, copy_obs);
    if (obs != copy_obs || a.reward != b.reward || a.terminated != b.terminated ||
        a.truncated != b.truncated) {
      problems.push_back(fmt::format("after save/load, step {} differs from the original", t));
      return;
    }
    if (original->episode_over()) {
      original->reset(std::nullopt, obs);
      copy->reset(std::nullopt, copy_obs);
    }
  }
}

}  // namespace

std::vector<std::string> check_env(const std::function<std::unique_ptr<Env>()>& make,
                                   const EnvCheckOptions& options) {
  std::vector<std::string> problems;
  auto first = make();
  auto second = make();
  if (first->observation_space().size() <= 0) problems.push_back("empty observation space");
  const Trace a = run(*first, options, options.seed, problems);
  const Trace b = run(*second, options, options.seed, problems);
  if (a.observations != b.observations || a.rewards != b.rewards || a.ends != b.ends)
    problems.push_back("same seed and actions gave different trajectories");
  const Trace c = run(*second, options, options.seed + 1, problems);
  if (c.observations == a.observations)
    problems.push_back("a different seed gave the same trajectory");
  check_save_load(make, options, problems);
  return problems;
}

}  // namespace gammarl
