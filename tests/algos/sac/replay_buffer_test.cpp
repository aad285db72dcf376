#include "gammarl/algos/sac/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <set>

namespace gammarl::sac {
namespace {

// Transition k has observation (k, -k), action k / 10, reward k, next observation
// (k + 1, -k - 1), terminated when k is a multiple of 3: every field identifies k.
void add_transitions(ReplayBuffer& buffer, int first, int count) {
  std::vector<float> obs, next, actions, rewards;
  std::vector<uint8_t> terminated;
  for (int k = first; k < first + count; ++k) {
    obs.insert(obs.end(), {float(k), float(-k)});
    next.insert(next.end(), {float(k + 1), float(-k - 1)});
    actions.push_back(k / 10.0f);
    rewards.push_back(float(k));
    terminated.push_back(k % 3 == 0);
  }
  buffer.add(obs, actions, rewards, next, terminated);
}

std::set<int> sampled_ids(const ReplayBuffer& buffer, Rng& rng, int batch) {
  std::vector<float> obs(batch * 2), actions(batch), rewards(batch), next(batch * 2),
      terminated(batch);
  buffer.sample(batch, rng, obs, actions, rewards, next, terminated);
  std::set<int> ids;
  for (int i = 0; i < batch; ++i) {
    const int k = static_cast<int>(rewards[i]);
    EXPECT_EQ(obs[2 * i], float(k));  // the fields of one sample belong together
    EXPECT_EQ(obs[2 * i + 1], float(-k));
    EXPECT_EQ(next[2 * i], float(k + 1));
    EXPECT_FLOAT_EQ(actions[i], k / 10.0f);
    EXPECT_EQ(terminated[i], k % 3 == 0 ? 1.0f : 0.0f);
    ids.insert(k);
  }
  return ids;
}

TEST(ReplayBuffer, SamplesOnlyStoredTransitionsUniformly) {
  ReplayBuffer buffer(100, 2, 1);
  add_transitions(buffer, 0, 10);
  EXPECT_EQ(buffer.size(), 10);
  Rng rng(1);
  std::vector<int> counts(10, 0);
  for (int repeat = 0; repeat < 200; ++repeat)
    for (int k : sampled_ids(buffer, rng, 50)) ++counts[k];
  for (int k = 0; k < 10; ++k) EXPECT_GT(counts[k], 150) << k;  // each id appears in most batches
}

TEST(ReplayBuffer, WrapsAroundOverwritingTheOldest) {
  ReplayBuffer buffer(8, 2, 1);
  add_transitions(buffer, 0, 5);
  add_transitions(buffer, 5, 6);  // 11 transitions into 8 rows: 0, 1, 2 are gone
  EXPECT_EQ(buffer.size(), 8);
  Rng rng(2);
  std::set<int> seen;
  for (int repeat = 0; repeat < 50; ++repeat)
    for (int k : sampled_ids(buffer, rng, 16)) seen.insert(k);
  EXPECT_EQ(seen, (std::set<int>{3, 4, 5, 6, 7, 8, 9, 10}));
}

TEST(ReplayBuffer, StateRoundTripSamplesTheSame) {
  ReplayBuffer a(16, 2, 1), b(16, 2, 1);
  add_transitions(a, 0, 20);
  StateWriter out;
  a.save_state(out);
  StateReader in(out.data());
  b.load_state(in);
  Rng ra(5), rb(5);
  EXPECT_EQ(sampled_ids(a, ra, 32), sampled_ids(b, rb, 32));
  ReplayBuffer other(8, 2, 1);
  StateReader again(out.data());
  EXPECT_THROW(other.load_state(again), std::runtime_error);
}

TEST(ReplayBuffer, RejectsBadSizesAndEmptySampling) {
  ReplayBuffer buffer(4, 2, 1);
  Rng rng(0);
  std::vector<float> obs(2), act(1), rew(1), next(2), term(1);
  EXPECT_THROW(buffer.sample(1, rng, obs, act, rew, next, term), std::logic_error);
  const std::vector<uint8_t> done{0};
  EXPECT_THROW(buffer.add(std::vector<float>(3), act, rew, next, done), std::invalid_argument);
}

}  // namespace
}  // namespace gammarl::sac
