#include "gammarl/envs/chain/chain.hpp"

#include <gtest/gtest.h>

#include "gammarl/core/registry.hpp"
#include "gammarl/core/serialize.hpp"

namespace gammarl::chain {
namespace {

constexpr int64_t kForward = 0, kBack = 1;

int64_t one_hot_index(const std::vector<float>& obs) {
  int64_t index = -1, ones = 0;
  for (size_t i = 0; i < obs.size(); ++i)
    if (obs[i] == 1.0f) {
      index = static_cast<int64_t>(i);
      ++ones;
    } else {
      EXPECT_EQ(obs[i], 0.0f);
    }
  EXPECT_EQ(ones, 1);
  return index;
}

// Without slips: forward walks the chain for nothing, then stays at its end for `large`;
// back pays `small` and returns to the start (Strens 2000).
TEST(Chain, WithoutSlipsFollowsTheChainsRules) {
  Chain env({.length = 4, .slip = 0.0, .small = 2.0, .large = 10.0, .max_steps = 100});
  std::vector<float> obs(4);
  env.reset(1, obs);
  EXPECT_EQ(one_hot_index(obs), 0);
  const double expected_forward[] = {0, 0, 0, 10, 10};
  for (int t = 0; t < 5; ++t) {
    const StepResult r = env.step(Action::discrete(kForward), obs);
    EXPECT_EQ(r.reward, expected_forward[t]) << "step " << t;
    EXPECT_EQ(one_hot_index(obs), std::min(t + 1, 3));
    EXPECT_FALSE(r.terminated);
  }
  const StepResult back = env.step(Action::discrete(kBack), obs);
  EXPECT_EQ(back.reward, 2.0);
  EXPECT_EQ(one_hot_index(obs), 0);
  EXPECT_EQ(env.step(Action::discrete(kBack), obs).reward, 2.0);  // back at the start: small again
}

TEST(Chain, SlipOneAlwaysTakesTheOtherAction) {
  Chain env({.length = 3, .slip = 1.0, .small = 2.0, .large = 10.0, .max_steps = 100});
  std::vector<float> obs(3);
  env.reset(7, obs);
  env.set_state(2);
  EXPECT_EQ(env.step(Action::discrete(kForward), obs).reward, 2.0);  // went back
  EXPECT_EQ(env.state(), 0);
  EXPECT_EQ(env.step(Action::discrete(kBack), obs).reward, 0.0);  // went forward
  EXPECT_EQ(env.state(), 1);
}

TEST(Chain, SlipsAtTheirRate) {
  Chain env({.length = 5, .slip = 0.2, .small = 2.0, .large = 10.0, .max_steps = 1 << 30});
  std::vector<float> obs(5);
  env.reset(3, obs);
  int slips = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    env.set_state(1);
    env.step(Action::discrete(kForward), obs);
    slips += env.state() == 0;
  }
  EXPECT_NEAR(slips / static_cast<double>(n), 0.2, 0.01);  // sd 0.0028
}

TEST(Chain, TruncatesAtMaxStepsAndNeverTerminates) {
  Chain env({.length = 5, .slip = 0.2, .small = 2.0, .large = 10.0, .max_steps = 7});
  std::vector<float> obs(5);
  env.reset(1, obs);
  for (int t = 1; t <= 7; ++t) {
    const StepResult r = env.step(Action::discrete(kForward), obs);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, t == 7) << "step " << t;
  }
}

TEST(Chain, DefaultsAreGymsNChainAndBadOptionsAreNamed) {
  const ChainConfig c = ChainConfig::from_options({});
  EXPECT_EQ(c.length, 5);
  EXPECT_EQ(c.slip, 0.2);
  EXPECT_EQ(c.small, 2.0);
  EXPECT_EQ(c.large, 10.0);
  EXPECT_EQ(c.max_steps, 1000);
  for (const auto& [key, value] : {std::pair{"length", "1"}, {"slip", "1.5"}, {"max_steps", "0"}}) {
    try {
      ChainConfig::from_options({{key, value}});
      ADD_FAILURE() << key << " = " << value << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("chain: option '") + key + "'"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(EnvRegistry::builtin().make("chain", {{"length", "9"}})->observation_space().size(), 9);
}

// Same seed, same episode; a saved state resumes the same stream of slips.
TEST(Chain, SaveAndLoadResumeExactly) {
  Chain a({.length = 5, .slip = 0.3, .small = 2.0, .large = 10.0, .max_steps = 1000});
  std::vector<float> obs(5);
  a.reset(11, obs);
  for (int t = 0; t < 13; ++t) a.step(Action::discrete(kForward), obs);
  StateWriter out;
  a.save_state(out);
  Chain b({.length = 5, .slip = 0.3, .small = 2.0, .large = 10.0, .max_steps = 1000});
  StateReader in(out.data());
  b.load_state(in);
  for (int t = 0; t < 50; ++t) {
    const double ra = a.step(Action::discrete(t % 3 == 0 ? kBack : kForward), obs).reward;
    const double rb = b.step(Action::discrete(t % 3 == 0 ? kBack : kForward), obs).reward;
    ASSERT_EQ(ra, rb) << "step " << t;
    ASSERT_EQ(a.state(), b.state());
  }
}

}  // namespace
}  // namespace gammarl::chain
