// The trainer's exchanges between data-parallel ranks (train/ranks, ppo/data_parallel),
// against a stand-in for rank 0 of a two-rank run whose other rank sends what the test
// says. The real MPI path is tested end to end by Cli.MpiDataParallel*.
#include <gtest/gtest.h>

#include <numeric>

#include "gammarl/algos/ppo/data_parallel.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/serialize.hpp"
#include "gammarl/train/ranks.hpp"

namespace gammarl {
namespace {

// Rank 0 of two; `other` is what rank 1 contributes to a gather.
class RankZeroOfTwo final : public dist::Collective {
 public:
  std::string other;
  std::vector<double> other_sum;
  int rank() const override { return 0; }
  int size() const override { return 2; }
  void sum(std::span<float>) override { ADD_FAILURE() << "no float sums expected"; }
  void sum(std::span<double> v) override {
    for (size_t i = 0; i < v.size(); ++i) v[i] += other_sum.at(i);
  }
  std::vector<std::string> gather(const std::string& bytes) override { return {bytes, other}; }
  std::string broadcast(const std::string& bytes) override { return bytes; }
  void barrier() override {}
  [[noreturn]] void abort(int) override { std::abort(); }
};

std::string checksum_bytes(uint64_t c) { return {reinterpret_cast<const char*>(&c), sizeof(c)}; }

TEST(Ranks, DifferingChecksumsStopTheRunNamingTheRankAndUpdate) {
  RankZeroOfTwo ranks;
  ranks.other = checksum_bytes(42);
  EXPECT_NO_THROW(train::check_ranks_agree(42, ranks, 7));
  ranks.other = checksum_bytes(43);
  try {
    train::check_ranks_agree(42, ranks, 7);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("after update 7, rank 1"), std::string::npos) << e.what();
  }
}

TEST(Ranks, EnvironmentStatesGoToRankZeroAndBackToEachRank) {
  RankZeroOfTwo ranks;
  const std::vector<uint8_t> mine{1, 2, 3};
  ranks.other = std::string("\x09\x08", 2);
  const std::vector<uint8_t> blob = train::gather_env_states(mine, ranks);
  EXPECT_EQ(train::env_state_for_rank(blob, ranks, "ckpt"), mine);
  // A one-process checkpoint (a VectorEnv state: positive environment count first) is refused.
  StateWriter solo;
  solo.write<int64_t>(4);
  try {
    train::env_state_for_rank(solo.data(), ranks, "ckpt");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("one process"), std::string::npos) << e.what();
  }
  // And a two-rank checkpoint in one process.
  try {
    train::env_state_for_rank(blob, dist::solo_process(), "ckpt");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("mpirun -np 2"), std::string::npos) << e.what();
  }
}

TEST(Ranks, EpisodesAreMergedByStepThenEnvironment) {
  RankZeroOfTwo ranks;  // rank 0 holds environments 0-1, rank 1 environments 2-3
  auto episode = [](int64_t step, int64_t env) {
    train::EpisodeAt e;
    e.step = step;
    e.record.env_index = env;
    e.record.metrics = {static_cast<double>(env)};
    return e;
  };
  // What rank 1 sends (its episodes at steps 0 and 5), captured from its own gather call.
  std::vector<train::EpisodeAt> theirs{episode(0, 3), episode(5, 2)};
  struct Capture final : dist::Collective {
    std::string sent;
    int rank() const override { return 1; }
    int size() const override { return 2; }
    void sum(std::span<float>) override {}
    void sum(std::span<double>) override {}
    std::vector<std::string> gather(const std::string& b) override { return sent = b, std::vector<std::string>{}; }
    std::string broadcast(const std::string& b) override { return b; }
    void barrier() override {}
    [[noreturn]] void abort(int) override { std::abort(); }
  } rank1;
  EXPECT_TRUE(train::gather_episodes(theirs, rank1).empty());
  ranks.other = rank1.sent;
  const std::vector<train::EpisodeAt> all =
      train::gather_episodes({episode(0, 1), episode(3, 0), episode(5, 1)}, ranks);
  std::vector<std::pair<int64_t, int64_t>> order;
  for (const auto& e : all) order.emplace_back(e.step, e.record.env_index);
  EXPECT_EQ(order, (std::vector<std::pair<int64_t, int64_t>>{{0, 1}, {0, 3}, {3, 0}, {5, 1}, {5, 2}}));
  EXPECT_EQ(all[1].record.metrics, std::vector<double>{3.0});
}

TEST(RolloutShard, ARankHoldsItsEnvironmentsRowsInMinibatchOrder) {
  // T = 2 steps, 2 ranks x 2 envs: global row t * 4 + env; rank 1 holds envs 2 and 3.
  const ppo::RolloutShard shard{2, 2, 1, 2};
  EXPECT_EQ(shard.global_rows(), 8);
  std::vector<int64_t> local;
  shard.local_rows(std::vector<int64_t>{7, 0, 2, 5, 3, 6}, local);
  EXPECT_EQ(local, (std::vector<int64_t>{3, 0, 1, 2}));  // 7 -> (1, 3), 2 -> (0, 2), 3, 6
  const ppo::RolloutShard solo{2, 4, 0, 1};
  solo.local_rows(std::vector<int64_t>{7, 0, 2}, local);
  EXPECT_EQ(local, (std::vector<int64_t>{7, 0, 2}));
}

TEST(RolloutShard, AdvantagesAreNormalisedOverTheWholeMinibatch) {
  // Rank 0 holds {1, 2}, rank 1 {3, 6}: mean 3, unbiased std sqrt(14 / 3).
  // Rank 1's two contributions happen to be equal: its sum 3 + 6 = 9, then its squared
  // deviations from the mean (3 - 3)^2 + (6 - 3)^2 = 9.
  RankZeroOfTwo two;
  two.other_sum = {9.0};
  std::vector<float> mine{1, 2};
  ppo::normalize_advantages(mine, 4, two);
  const double std = std::sqrt(14.0 / 3.0);
  EXPECT_NEAR(mine[0], (1 - 3) / (std + 1e-8), 1e-6);
  EXPECT_NEAR(mine[1], (2 - 3) / (std + 1e-8), 1e-6);
}

}  // namespace
}  // namespace gammarl
