// The toy controller of docs/architecture.md ("How to add a gamma controller"), written in
// a test and trained by PPO and SAC through TrainOptions::controller: a new controller
// plugs in without a change to the learners, their probes or the loop, logs its own
// column, rests the probes once it stops, and resumes exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gammarl/discount/bandit.hpp"
#include "gammarl/discount/controller.hpp"
#include "gammarl/train/trainer.hpp"
#include "tiny_runs.hpp"

namespace gammarl::train {
namespace {
namespace fs = std::filesystem;
using discount::Controller;
using discount::Measurement;

// Learns at gamma; asks for A(gamma) and A(gamma') with gamma' = 1 - (1 - gamma) / 2; moves to
// gamma' when that pays, up to a cap, then stops (docs/architecture.md).
class LookFurther final : public Controller {
 public:
  LookFurther(double gamma, double cap) : gamma_(gamma), cap_(cap) {}
  std::string kind() const override { return "look-further"; }
  double gamma() const override { return gamma_; }
  std::vector<double> measured() const override {
    return frozen() ? std::vector<double>{} : std::vector<double>{gamma_, next()};
  }
  void observe(const Measurement& m) override {
    ++observed_;
    if (!frozen() && m.advantage[1] > m.advantage[0]) gamma_ = std::min(next(), cap_);
  }
  bool frozen() const override { return gamma_ >= cap_; }
  std::vector<std::pair<std::string, double>> log_values() const override {
    return {{"gamma", gamma_}, {"gamma_next", next()}};
  }
  std::map<std::string, double> state() const override { return {{"gamma", gamma_}}; }
  void load_state(const std::map<std::string, double>& s) override { gamma_ = s.at("gamma"); }
  int observed_ = 0;

 private:
  double next() const { return 1.0 - (1.0 - gamma_) / 2.0; }
  double gamma_, cap_;
};

// The rows of a CSV written by the trainer, each as name -> text.
std::vector<std::map<std::string, std::string>> rows(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  auto split = [](const std::string& row) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream s(row);
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!row.empty() && row.back() == ',') cells.emplace_back();
    return cells;
  };
  std::getline(in, line);
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> out;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < header.size(); ++k) row[header[k]] = k < cells.size() ? cells[k] : "";
    out.push_back(row);
  }
  return out;
}

// tiny_runs.hpp's runs, longer, so that the toy reaches its cap and rests its probes.
RunConfig tiny(const std::string& algo) {
  RunConfig c = algo == "ppo" ? tiny::tiny_cartpole() : tiny::tiny_sac();
  c.checkpoint_every = 1000;
  c.total_steps = algo == "ppo" ? 16 * 4 * 32 : 1600;
  c.sac.buffer_size = 2000;
  return c;
}

TrainOptions with_toy(const std::string& dir, LookFurther** made = nullptr) {
  TrainOptions o = tiny::quiet(dir);
  o.controller = [made] {
    auto c = std::make_unique<LookFurther>(0.5, 0.97);
    if (made) *made = c.get();
    return c;
  };
  return o;
}

class CustomController : public ::testing::TestWithParam<std::string> {};

TEST_P(CustomController, TrainsLogsItsColumnRestsItsProbesAndResumesExactly) {
  const RunConfig config = tiny(GetParam());
  const fs::path whole = fs::temp_directory_path() / ("gammarl_toy_whole_" + GetParam());
  const fs::path parts = fs::temp_directory_path() / ("gammarl_toy_parts_" + GetParam());
  fs::remove_all(whole);
  fs::remove_all(parts);
  LookFurther* toy = nullptr;
  const TrainSummary summary = train(config, with_toy(whole.string(), &toy));
  EXPECT_EQ(summary.schedule, "look-further");
  const auto updates = rows(whole / "updates.csv");
  ASSERT_FALSE(updates.empty());
  const char* probe_loss = GetParam() == "ppo" ? "probe_value_loss" : "probe_critic_loss";
  bool rose = false, rested = false;
  for (const auto& row : updates) {
    ASSERT_TRUE(row.contains("gamma_next"));  // the controller's own column, by its name
    const double gamma = std::stod(row.at("gamma"));
    EXPECT_DOUBLE_EQ(std::stod(row.at("gamma_next")), 1.0 - (1.0 - gamma) / 2.0);
    EXPECT_TRUE(row.at("gamma_hi").empty());  // the standard columns it has no value for
    rose = rose || gamma > 0.5;
    // The probes train while it measures (a loss) and rest once it stops (none).
    if (std::stod(row.at(probe_loss)) == 0.0 && gamma >= 0.97) rested = true;
  }
  EXPECT_TRUE(rose) << "gamma never moved in " << updates.size() << " updates";
  // The first update that learned (SAC's first iteration only fills the buffer) trained them.
  const auto learned = std::find_if(updates.begin(), updates.end(), [](const auto& row) {
    return !row.contains("gradient_steps") || std::stod(row.at("gradient_steps")) > 0;
  });
  ASSERT_NE(learned, updates.end());
  EXPECT_GT(std::stod(learned->at(probe_loss)), 0.0);
  if (summary.frozen) {
    EXPECT_TRUE(rested);
  }

  // Interrupted after 5 updates and resumed: the same files as the whole run.
  TrainOptions first = with_toy(parts.string());
  first.stop_after_updates = 5;
  train(config, first);
  TrainOptions rest = with_toy(parts.string());
  rest.resume = true;
  train(config, rest);
  EXPECT_EQ(tiny::read(whole / "episodes.csv"), tiny::read(parts / "episodes.csv"));
  EXPECT_EQ(tiny::read(whole / "updates.csv"), tiny::read(parts / "updates.csv"));
}

INSTANTIATE_TEST_SUITE_P(Learners, CustomController, ::testing::Values("ppo", "sac"));

// Trains `config` whole and in two calls (stopped after 5 updates, then resumed), in folders
// named after `name`: the same episodes.csv and updates.csv. Returns the whole run's folder.
fs::path expect_exact_resume(const RunConfig& config, const std::string& name) {
  const fs::path whole = fs::temp_directory_path() / ("gammarl_" + name + "_whole");
  const fs::path parts = fs::temp_directory_path() / ("gammarl_" + name + "_parts");
  fs::remove_all(whole);
  fs::remove_all(parts);
  train(config, tiny::quiet(whole.string()));
  train(config, tiny::quiet(parts.string(), 5));
  TrainOptions rest = tiny::quiet(parts.string());
  rest.resume = true;
  train(config, rest);
  EXPECT_EQ(tiny::read(whole / "episodes.csv"), tiny::read(parts / "episodes.csv")) << name;
  EXPECT_EQ(tiny::read(whole / "updates.csv"), tiny::read(parts / "updates.csv")) << name;
  return whole;
}

// The bandit over gammas from a config: one value head per arm, the policy learning from the
// played arm's, gamma logged per update from the arms, and an exact resume (its window and
// random stream are in the checkpoint).
TEST_P(CustomController, BanditFromTheConfigTrainsAndResumesExactly) {
  RunConfig config = tiny(GetParam());
  config.discount.kind = "bandit";
  config.discount.bandit_arms = 3;
  config.discount.bandit_window = 6;
  if (GetParam() == "sac") config.sac.learning_starts = 0;
  const fs::path whole = expect_exact_resume(config, "bandit_" + GetParam());
  const std::vector<double> arms = discount::bandit_arms(0.5, 0.995, 3);
  std::set<std::string> played;
  for (const auto& row : rows(whole / "updates.csv")) {
    const auto arm = static_cast<size_t>(std::stod(row.at("arm")));
    ASSERT_LT(arm, arms.size());
    EXPECT_DOUBLE_EQ(std::stod(row.at("gamma")), arms[arm]);
    played.insert(row.at("arm"));
  }
  EXPECT_GE(played.size(), 2u) << "the bandit never changed arm";
}

// The meta-gradient discount from a config: one probe critic at the reference discount, gamma
// and the meta-gradient logged per update, gamma moving, and an exact resume (Adam on eta in
// the controller's state, PPO's trace in meta_trace.pt).
TEST_P(CustomController, MetaGradientFromTheConfigTrainsAndResumesExactly) {
  RunConfig config = tiny(GetParam());
  config.discount.kind = "meta";
  config.discount.meta_lr = 0.05;
  if (GetParam() == "sac") config.sac.learning_starts = 0;
  const fs::path whole = expect_exact_resume(config, "meta_" + GetParam());
  const auto updates = rows(whole / "updates.csv");
  ASSERT_GE(updates.size(), 6u);
  int measured = 0;
  for (const auto& row : updates) {
    measured += std::stod(row.at("meta_gradient")) != 0.0;
    EXPECT_NEAR(std::stod(row.at("gamma")), 1.0 / (1.0 + std::exp(-std::stod(row.at("eta")))),
                1e-9);
  }
  EXPECT_GE(measured, static_cast<int>(updates.size()) - 2);
  EXPECT_NE(updates.front().at("gamma"), updates.back().at("gamma")) << "gamma never moved";
}

}  // namespace
}  // namespace gammarl::train
