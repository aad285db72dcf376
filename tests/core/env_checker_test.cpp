#include "gammarl/core/env_checker.hpp"

#include <gtest/gtest.h>

#include "gammarl/core/registry.hpp"

namespace gammarl {
namespace {

TEST(EnvChecker, EveryRegisteredEnvironmentPasses) {
  const EnvRegistry& registry = EnvRegistry::builtin();
  ASSERT_GE(registry.names().size(), 3u);
  for (const auto& name : registry.names()) {
    const auto problems = check_env([&] { return registry.make(name); });
    EXPECT_TRUE(problems.empty()) << name << ": " << (problems.empty() ? "" : problems.front());
  }
}

// A broken environment: its observation leaves the space and it ignores the seed's stream
// (a global counter makes two instances differ). The checker must catch both.
class BrokenEnv final : public Env {
 public:
  BrokenEnv() : Env(Space::box({1}, 0.0f, 1.0f), Space::discrete(2), 10) {}

 protected:
  void reset_impl(std::span<float> obs) override { obs[0] = 0.0f; }
  StepResult step_impl(const Action&, std::span<float> obs) override {
    static int calls = 0;
    obs[0] = static_cast<float>(++calls % 3);  // 2 is outside [0, 1]
    return {static_cast<double>(calls), false, false};
  }
  void save_impl(StateWriter&) const override {}
  void load_impl(StateReader&) override {}
};

TEST(EnvChecker, CatchesABrokenEnvironment) {
  const auto problems = check_env([] { return std::make_unique<BrokenEnv>(); }, {.steps = 50});
  bool outside = false, nondeterministic = false;
  for (const auto& p : problems) {
    outside |= p.find("outside the observation space") != std::string::npos;
    nondeterministic |= p.find("different trajectories") != std::string::npos;
  }
  EXPECT_TRUE(outside);
  EXPECT_TRUE(nondeterministic);
}

TEST(Env, StepAfterTheEndIsRefusedAndTruncationIsNotTermination) {
  auto env = make_env("Pendulum-v1");
  std::vector<float> obs(3);
  const float torque = 0.0f;
  env->reset(1, obs);
  StepResult result;
  for (int t = 0; t < 200; ++t) result = env->step(Action::continuous({&torque, 1}), obs);
  EXPECT_TRUE(result.truncated);
  EXPECT_FALSE(result.terminated);
  EXPECT_THROW(env->step(Action::continuous({&torque, 1}), obs), std::logic_error);
}

}  // namespace
}  // namespace gammarl
