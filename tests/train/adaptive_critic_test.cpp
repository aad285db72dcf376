// The adaptive discount's probe critics (discount.critic = "separate"), end to end through
// the trainer: they change nothing the agent does, and they measure both discounts alike.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gammarl/discount/adaptive.hpp"
#include "gammarl/train/trainer.hpp"

namespace gammarl::train {
namespace {
namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gammarl_probe_" + name);
  fs::remove_all(dir);
  return dir.string();
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One column of a CSV file written by the trainer (no quoting there), as text.
std::vector<std::string> column(const fs::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& row) {
    std::vector<std::string> cells;
    std::stringstream s(row);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!row.empty() && row.back() == ',') cells.emplace_back();
    return cells;
  };
  const auto header = split(line);
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  EXPECT_LT(at, static_cast<long>(header.size())) << name;
  std::vector<std::string> out;
  while (std::getline(in, line)) out.push_back(split(line)[static_cast<size_t>(at)]);
  return out;
}

// Replays another run's discounts with one critic head and no probes: what a fixed-gamma
// agent given the same sequence would do. after[env_steps] is the gamma the other run logged
// after the update that ended at env_steps.
class ReplaySchedule final : public discount::Controller {
 public:
  ReplaySchedule(double first, std::map<int64_t, double> after)
      : gamma_(first), after_(std::move(after)) {}
  std::string kind() const override { return "replay"; }
  double gamma() const override { return gamma_; }
  void observe(const discount::Measurement& m) override { gamma_ = after_.at(m.env_steps); }
  bool frozen() const override { return false; }
  std::vector<std::pair<std::string, double>> log_values() const override {
    return {{"gamma", gamma_}};
  }
  std::map<std::string, double> state() const override { return {{"gamma", gamma_}}; }
  void load_state(const std::map<std::string, double>& s) override { gamma_ = s.at("gamma"); }

 private:
  double gamma_;
  std::map<int64_t, double> after_;
};

// Both discounts equal and never moving; counts how often A_lo < A_hi. shared = true puts
// the second discount on the agent's critic as an extra head (the first implementation).
class EqualDiscounts final : public discount::Controller {
 public:
  EqualDiscounts(double gamma, bool shared, int* below, int* compared)
      : gamma_(gamma), shared_(shared), below_(below), compared_(compared) {}
  std::string kind() const override { return "equal"; }
  double gamma() const override { return gamma_; }
  std::vector<double> measured() const override { return {gamma_, gamma_}; }
  discount::Critics critics() const override {
    return shared_ ? discount::Critics::agent_heads : discount::Critics::probes;
  }
  void observe(const discount::Measurement& m) override {
    ++*compared_;
    if (m.advantage[0] < m.advantage[1]) ++*below_;
  }
  bool frozen() const override { return false; }
  std::vector<std::pair<std::string, double>> log_values() const override {
    return {{"gamma", gamma_}};
  }
  std::map<std::string, double> state() const override { return {}; }
  void load_state(const std::map<std::string, double>&) override {}

 private:
  double gamma_;
  bool shared_;
  int *below_, *compared_;
};

RunConfig tiny_ppo(const std::string& env) {
  RunConfig c;
  c.env = env;
  c.env_threads = 1;
  c.checkpoint_every = 1000;
  c.ppo.rollout_steps = 32;
  c.ppo.minibatches = 2;
  c.ppo.epochs = 2;
  c.network.hidden = {16};
  if (env == "tetris") {
    c.network.torso = "cnn";
    c.network.activation = "relu";
    c.network.shared = true;
    c.network.hidden = {32};
    c.network.conv_channels = {4, 4};
    c.env_options = {{"max_pieces", "20"}};
  }
  c.total_steps = 12 * 4 * 32;
  return c;
}

RunConfig tiny_sac() {
  RunConfig c;
  c.algo = "sac";
  c.env = "Pendulum-v1";
  c.env_threads = 1;
  c.checkpoint_every = 1000;
  c.total_steps = 1200;
  c.sac.adapt_every = 100;
  c.sac.learning_starts = 100;
  c.sac.batch_size = 32;
  c.sac.buffer_size = 2000;
  c.sac.hidden = {16, 16};
  return c;
}

TrainOptions quiet(const std::string& dir) {
  TrainOptions o;
  o.run_dir = dir;
  o.progress = false;
  return o;
}

// The gamma a run logged after each update, by the update's last env step.
std::map<int64_t, double> gammas_after(const fs::path& run) {
  const auto steps = column(run / "updates.csv", "env_steps");
  const auto gammas = column(run / "updates.csv", "gamma");
  std::map<int64_t, double> out;
  for (size_t k = 0; k < steps.size(); ++k) out[std::stoll(steps[k])] = std::stod(gammas[k]);
  return out;
}

std::vector<std::string> moves(const fs::path& run) { return column(run / "updates.csv", "moved"); }

// An adaptive run with its probe critics and a run that replays the same discounts without
// any probe give byte-identical episodes and policy losses: the probes touch none of the
// agent's parameters and draw none of its random numbers.
TEST(AdaptiveCritic, SeparateProbesLeaveTheAgentExactlyAFixedGammaAgent) {
  for (RunConfig config : {tiny_ppo("CartPole-v1"), tiny_ppo("tetris"), tiny_sac()}) {
    config.discount.kind = "adaptive";
    config.discount.critic = "separate";
    config.discount.warmup = 0;
    config.discount.step = 0.05;  // gamma moves every update of this short run
    const std::string adaptive = fresh_dir("adaptive"), replay = fresh_dir("replay");
    train(config, quiet(adaptive));
    const auto gammas = gammas_after(adaptive);
    const auto moved = moves(adaptive);
    EXPECT_GT(std::count(moved.begin(), moved.end(), "1"), 0) << config.env << ": gamma_lo rose";
    TrainOptions replayed = quiet(replay);
    replayed.controller = [&] {
      return std::make_unique<ReplaySchedule>(config.discount.gamma_lo, gammas);
    };
    train(config, replayed);
    EXPECT_EQ(read(fs::path(adaptive) / "episodes.csv"), read(fs::path(replay) / "episodes.csv"))
        << config.env;
    const char* loss = config.algo == "sac" ? "actor_loss" : "policy_loss";
    EXPECT_EQ(column(fs::path(adaptive) / "updates.csv", loss),
              column(fs::path(replay) / "updates.csv", loss))
        << config.env;
  }
}

// SAC measures the agent's A(gamma) (two critic passes per gradient step) only for a
// controller that observes it or when sac.log_advantage asks: a fixed or progressive run
// leaves updates.csv's adv_lo empty, and with log_advantage fills it, every other number the
// same (the pass draws no random numbers and changes no parameter).
TEST(SacAdvantage, MeasuredOnlyWhereObservedOrAsked) {
  for (const char* kind : {"fixed", "progressive"}) {
    RunConfig config = tiny_sac();
    config.discount.kind = kind;
    const std::string plain = fresh_dir(fmt::format("{}_plain", kind)),
                      logged = fresh_dir(fmt::format("{}_logged", kind));
    train(config, quiet(plain));
    config.sac.log_advantage = true;
    train(config, quiet(logged));
    const auto left_out = column(fs::path(plain) / "updates.csv", "adv_lo");
    const auto measured = column(fs::path(logged) / "updates.csv", "adv_lo");
    ASSERT_EQ(left_out.size(), measured.size()) << kind;
    ASSERT_GT(measured.size(), 2u) << kind;
    for (size_t k = 0; k < measured.size(); ++k) {
      EXPECT_EQ(left_out[k], "") << kind << ", update " << k + 1;
      EXPECT_NE(measured[k], "") << kind << ", update " << k + 1;
    }
    EXPECT_NE(std::stod(measured.back()), 0.0) << kind;
    EXPECT_EQ(read(fs::path(plain) / "episodes.csv"), read(fs::path(logged) / "episodes.csv"))
        << kind;
    for (const char* loss : {"actor_loss", "critic_loss", "q_mean", "gamma"})
      EXPECT_EQ(column(fs::path(plain) / "updates.csv", loss),
                column(fs::path(logged) / "updates.csv", loss))
          << kind << ": " << loss;
  }
}

// The shared critic is not so: its gamma_hi head changes the agent's learning.
TEST(AdaptiveCritic, TheSharedCriticChangesTheAgent) {
  RunConfig config = tiny_ppo("CartPole-v1");
  config.discount.kind = "adaptive";
  config.discount.critic = "shared";
  config.discount.warmup = 0;
  config.discount.step = 0.05;
  const std::string adaptive = fresh_dir("shared"), replay = fresh_dir("shared_replay");
  train(config, quiet(adaptive));
  const auto gammas = gammas_after(adaptive);
  TrainOptions replayed = quiet(replay);
  replayed.controller = [&] {
    return std::make_unique<ReplaySchedule>(config.discount.gamma_lo, gammas);
  };
  train(config, replayed);
  EXPECT_NE(column(fs::path(adaptive) / "updates.csv", "policy_loss"),
            column(fs::path(replay) / "updates.csv", "policy_loss"));
}

// With both discounts equal, A_lo < A_hi must be a coin flip: 40-60% of the comparisons
// over runs of a few seeds (the shared SAC heads, where the actor exploits head 0, gave
// A_lo < A_hi nearly always; docs/discount.md).
double below_fraction(RunConfig config, bool shared, int seeds) {
  int below = 0, compared = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    config.seed = static_cast<uint64_t>(seed);
    // Each test its own folder: ctest runs the probe and shared-head tests at once.
    TrainOptions o = quiet(
        fresh_dir(fmt::format("sign_{}_{}_{}", config.algo, shared ? "shared" : "probes", seed)));
    o.controller = [&] { return std::make_unique<EqualDiscounts>(0.9, shared, &below, &compared); };
    train(config, o);
  }
  return static_cast<double>(below) / std::max(compared, 1);
}

TEST(AdaptiveCritic, SignTestPpoProbesAreSymmetric) {
  RunConfig config = tiny_ppo("CartPole-v1");
  config.total_steps = 60 * 4 * 32;
  const double fraction = below_fraction(config, false, 3);
  RecordProperty("below_fraction", std::to_string(fraction));
  EXPECT_GE(fraction, 0.4);
  EXPECT_LE(fraction, 0.6);
}

RunConfig sign_test_sac() {
  RunConfig config = tiny_sac();
  config.sac.adapt_every = 50;
  config.total_steps = 61 * 50;
  config.sac.hidden = {64, 64};  // at {16, 16} the shared heads' bias is too weak to see
  return config;
}

TEST(AdaptiveCritic, SignTestSacProbesAreSymmetric) {
  const double fraction = below_fraction(sign_test_sac(), false, 3);
  RecordProperty("below_fraction", std::to_string(fraction));
  EXPECT_GE(fraction, 0.4);
  EXPECT_LE(fraction, 0.6);
}

// The same test on the shared heads fails: the actor maximises head 0, inflating its V.
TEST(AdaptiveCritic, SignTestSacSharedHeadsAreBiased) {
  const double fraction = below_fraction(sign_test_sac(), true, 3);
  RecordProperty("below_fraction", std::to_string(fraction));
  EXPECT_GT(fraction, 0.6);
}

}  // namespace
}  // namespace gammarl::train

namespace gammarl::train {
namespace {

// run.stop_at_freeze ends a run, as finished, at the update where the schedule froze; up to
// there it is exactly the full run.
TEST(AdaptiveCritic, StopAtFreezeEndsTheRunWhereTheFullRunFroze) {
  RunConfig config = tiny_ppo("CartPole-v1");
  config.discount.kind = "adaptive";
  config.discount.warmup = 0;
  config.discount.step = 0.2;  // the bounds meet within a few updates
  const std::string full = fresh_dir("freeze_full"), cut = fresh_dir("freeze_cut");
  const TrainSummary whole = train(config, quiet(full));
  ASSERT_TRUE(whole.frozen);
  ASSERT_LT(whole.frozen_at_update, whole.updates);
  config.stop_at_freeze = true;
  const TrainSummary stopped = train(config, quiet(cut));
  EXPECT_TRUE(stopped.finished);
  EXPECT_EQ(stopped.updates, whole.frozen_at_update);
  EXPECT_EQ(stopped.gamma, whole.gamma);
  const std::string summary = read(fs::path(cut) / "summary.toml");
  EXPECT_NE(summary.find("stopped_at_freeze = true"), std::string::npos);
  const std::string cut_updates = read(fs::path(cut) / "updates.csv");
  EXPECT_EQ(read(fs::path(full) / "updates.csv").substr(0, cut_updates.size()), cut_updates);
}

}  // namespace
}  // namespace gammarl::train
