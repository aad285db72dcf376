#include "gammarl/train/trainer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "tiny_runs.hpp"
#include "gammarl/train/policy.hpp"

namespace gammarl::train {
namespace {
namespace fs = std::filesystem;
using namespace tiny;

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gammarl_train_" + name);
  fs::remove_all(dir);
  return dir.string();
}


size_t lines(const fs::path& path) {
  const std::string text = read(path);
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}


// A tiny Tetris run with a CNN torso and a short episode cap, so episodes end.
RunConfig tiny_tetris() {
  RunConfig c;
  c.env = "tetris";
  c.total_steps = 5 * 4 * 16;
  c.env_threads = 2;
  c.ppo.rollout_steps = 16;
  c.ppo.minibatches = 2;
  c.ppo.epochs = 1;
  c.network.torso = "cnn";
  c.network.activation = "relu";
  c.network.hidden = {32};
  c.network.conv_channels = {4, 4};
  c.env_options = {{"max_pieces", "20"}};
  c.discount.kind = "progressive";
  c.discount.epoch_steps = 64;
  return c;
}



TEST(Trainer, SmokeRunOnCartPoleWritesEveryFile) {
  const std::string dir = fresh_dir("smoke_cartpole");
  const TrainSummary s = train(tiny_cartpole(), quiet(dir));
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.updates, 6);
  EXPECT_EQ(s.env_steps, 6 * 128);
  EXPECT_GT(s.episodes, 0);
  for (const char* file : {"config.toml", "episodes.csv", "updates.csv", "timing.csv",
                           "summary.toml", "checkpoints/latest"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / file)) << file;
  EXPECT_EQ(lines(fs::path(dir) / "updates.csv"), 7u);  // header + 6 updates
  EXPECT_EQ(lines(fs::path(dir) / "episodes.csv"), static_cast<size_t>(s.episodes + 1));
  const std::string header = read(fs::path(dir) / "updates.csv").substr(0, 200);
  EXPECT_NE(
      header.find("policy_loss,value_loss,entropy,approx_kl,clip_fraction,explained_variance"),
      std::string::npos);
  EXPECT_NE(header.find("gamma,gamma_hi,adv_lo,adv_hi,adv_se,moved,sigma"), std::string::npos);
  // Checkpoints every 2 updates plus the last; the newest 2 are kept.
  EXPECT_EQ(*latest_checkpoint(dir), (fs::path(dir) / "checkpoints" / "update-000006").string());
  EXPECT_FALSE(fs::exists(fs::path(dir) / "checkpoints" / "update-000002"));
}

TEST(Trainer, SmokeRunOnTetrisWithLinesCleared) {
  const std::string dir = fresh_dir("smoke_tetris");
  const TrainSummary s = train(tiny_tetris(), quiet(dir));
  EXPECT_TRUE(s.finished);
  EXPECT_GT(s.episodes, 0);
  EXPECT_NE(read(fs::path(dir) / "episodes.csv").find("lines_cleared,pieces_placed,gamma"),
            std::string::npos);
  EXPECT_GT(s.gamma, 0.9);  // progressive: rose from 0.9 after epochs of 64 steps
}

TEST(Trainer, SameSeedSameThreadsGiveIdenticalMetrics) {
  const std::string a = fresh_dir("det_a"), b = fresh_dir("det_b");
  train(tiny_cartpole(), quiet(a));
  train(tiny_cartpole(), quiet(b));
  EXPECT_EQ(read(fs::path(a) / "episodes.csv"), read(fs::path(b) / "episodes.csv"));
  EXPECT_EQ(read(fs::path(a) / "updates.csv"), read(fs::path(b) / "updates.csv"));
  RunConfig other = tiny_cartpole();
  other.seed = 2;
  const std::string c = fresh_dir("det_c");
  train(other, quiet(c));
  EXPECT_NE(read(fs::path(a) / "episodes.csv"), read(fs::path(c) / "episodes.csv"));
}

// Stop after 3 updates (a checkpoint is written), resume, finish: the metrics must be
// byte-identical to an uninterrupted run's.
TEST(Trainer, ResumingGivesExactlyTheUninterruptedMetrics) {
  for (const RunConfig& config : {tiny_cartpole(), tiny_tetris(), tiny_sac(), tiny_ppo_pendulum()}) {
    const std::string whole = fresh_dir("resume_whole"), parts = fresh_dir("resume_parts");
    train(config, quiet(whole));
    TrainOptions first = quiet(parts);
    first.stop_after_updates = 3;
    const TrainSummary stopped = train(config, first);
    EXPECT_FALSE(stopped.finished);
    EXPECT_EQ(stopped.updates, 3);
    const TrainSummary done = resume(parts, quiet(parts));
    EXPECT_TRUE(done.finished);
    EXPECT_EQ(read(fs::path(whole) / "episodes.csv"), read(fs::path(parts) / "episodes.csv"))
        << config.env;
    EXPECT_EQ(read(fs::path(whole) / "updates.csv"), read(fs::path(parts) / "updates.csv"))
        << config.env;
    // The final checkpoints too, byte for byte (model, optimizer, state, replay buffer).
    const fs::path a = *latest_checkpoint(whole), b = *latest_checkpoint(parts);
    EXPECT_EQ(a.filename(), b.filename());
    int files = 0;
    for (const auto& entry : fs::directory_iterator(a)) {
      EXPECT_EQ(read(entry.path()), read(b / entry.path().filename()))
          << config.env << ": " << entry.path().filename();
      ++files;
    }
    EXPECT_GE(files, 4) << config.env;
  }
}

// `train --resume DIR --set run.total_steps=N`: a finished run, extended, is exactly the run
// configured that long from the start (PPO without annealing, SAC with its replay buffer).
TEST(Trainer, ExtendingAFinishedRunEqualsTheLongerRun) {
  RunConfig ppo = tiny_cartpole();
  ppo.ppo.anneal_lr = false;
  for (const RunConfig& config : {ppo, tiny_sac()}) {
    RunConfig longer = config;
    longer.total_steps = 2 * config.total_steps;
    const std::string whole = fresh_dir("extend_whole"), parts = fresh_dir("extend_parts");
    train(longer, quiet(whole));
    ASSERT_TRUE(train(config, quiet(parts)).finished);
    ASSERT_TRUE(fs::exists(fs::path(parts) / "summary.toml"));
    TrainOptions extend = quiet(parts);
    extend.extend_to_steps = longer.total_steps;
    const TrainSummary done = resume(parts, extend);
    EXPECT_TRUE(done.finished);
    EXPECT_EQ(read(fs::path(whole) / "episodes.csv"), read(fs::path(parts) / "episodes.csv"))
        << config.algo;
    EXPECT_EQ(read(fs::path(whole) / "updates.csv"), read(fs::path(parts) / "updates.csv"))
        << config.algo;
    EXPECT_EQ(read(fs::path(whole) / "config.toml"), read(fs::path(parts) / "config.toml"));
    EXPECT_TRUE(fs::exists(fs::path(parts) / "summary.toml"));
  }
}

TEST(Trainer, ExtensionIsRefusedWhereItCannotBeWhatItSays) {
  const RunConfig config = tiny_cartpole();  // ppo.anneal_lr = true
  const std::string dir = fresh_dir("extend_refused");
  train(config, quiet(dir));
  const std::string summary = read(fs::path(dir) / "summary.toml");
  auto extend = [&](int64_t steps, bool anneal) {
    TrainOptions o = quiet(dir);
    o.extend_to_steps = steps;
    o.extend_anneal = anneal;
    return resume(dir, o);
  };
  auto message = [&](int64_t steps, bool anneal) {
    try {
      extend(steps, anneal);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(config.total_steps, false).find("does not extend"), std::string::npos);
  EXPECT_NE(message(2 * config.total_steps, false).find("--extend-anneal"), std::string::npos);
  // Refused extensions leave the finished run as it was.
  EXPECT_EQ(read(fs::path(dir) / "summary.toml"), summary);
  EXPECT_NE(read(fs::path(dir) / "config.toml").find("total_steps = 768 "), std::string::npos);
  // With --extend-anneal the decay is recomputed over the new length: update 7 of 12 runs at
  // learning_rate x (1 - 6/12).
  ASSERT_TRUE(extend(2 * config.total_steps, true).finished);
  std::istringstream rows(read(fs::path(dir) / "updates.csv"));
  std::string line;
  for (int i = 0; i <= 7; ++i) std::getline(rows, line);  // header + 7 rows
  ASSERT_EQ(line.substr(0, 2), "7,");
  const size_t lr_start = line.find(',', line.find(',', line.find(',') + 1) + 1) + 1;
  EXPECT_NEAR(std::stod(line.substr(lr_start)), config.ppo.learning_rate * 0.5, 1e-12);
}

// Rows logged after the last checkpoint (a crash before the next one) are cut on resume.
TEST(Trainer, ResumeCutsRowsWrittenAfterTheCheckpoint) {
  const std::string whole = fresh_dir("cut_whole"), parts = fresh_dir("cut_parts");
  train(tiny_cartpole(), quiet(whole));
  TrainOptions first = quiet(parts);
  first.stop_after_updates = 2;
  train(tiny_cartpole(), first);
  std::ofstream(fs::path(parts) / "updates.csv", std::ios::app) << "999,garbage\n";
  resume(parts, quiet(parts));
  EXPECT_EQ(read(fs::path(whole) / "updates.csv"), read(fs::path(parts) / "updates.csv"));
}

TEST(Trainer, SacSmokeRunLearnsAndLogsItsColumns) {
  const std::string dir = fresh_dir("sac_smoke");
  const TrainSummary s = train(tiny_sac(), quiet(dir));
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.updates, 6);
  EXPECT_EQ(s.env_steps, 600);
  EXPECT_EQ(s.episodes, 3);  // Pendulum-v1 episodes are 200 steps
  const std::string updates = read(fs::path(dir) / "updates.csv");
  EXPECT_EQ(updates.rfind("update,env_steps,episodes,learning_rate,gradient_steps,critic_loss,"
                          "actor_loss,alpha,entropy,q_mean,td_error_sq,probe_critic_loss,gamma,gamma_hi",
                          0),
            0u);
  EXPECT_NE(updates.find("\n1,100,0,0.0003,0,"), std::string::npos);    // no step before learning
  EXPECT_NE(updates.find("\n2,200,1,0.0003,100,"), std::string::npos);  // then one per env step
  EXPECT_TRUE(fs::exists(fs::path(*latest_checkpoint(dir)) / "replay.bin"));
}

TEST(Trainer, SacSameSeedGivesIdenticalMetrics) {
  const std::string a = fresh_dir("sac_det_a"), b = fresh_dir("sac_det_b");
  train(tiny_sac(), quiet(a));
  train(tiny_sac(), quiet(b));
  EXPECT_EQ(read(fs::path(a) / "episodes.csv"), read(fs::path(b) / "episodes.csv"));
  EXPECT_EQ(read(fs::path(a) / "updates.csv"), read(fs::path(b) / "updates.csv"));
}

// Without the replay buffer in the checkpoint a resumed run starts with an empty buffer: it
// still finishes, and no replay.bin is written.
TEST(Trainer, SacResumesWithoutTheReplayBufferWhenAskedTo) {
  RunConfig c = tiny_sac();
  c.sac.save_replay = false;
  const std::string dir = fresh_dir("sac_noreplay");
  TrainOptions first = quiet(dir);
  first.stop_after_updates = 2;
  train(c, first);
  EXPECT_FALSE(fs::exists(fs::path(*latest_checkpoint(dir)) / "replay.bin"));
  EXPECT_TRUE(resume(dir, quiet(dir)).finished);
}

TEST(Trainer, SacTrainsBothReachTasks) {
  for (const char* env : {"reach-episodic", "reach-continuing"}) {
    RunConfig c = tiny_sac(env);
    c.total_steps = 300;
    const std::string dir = fresh_dir(std::string("sac_") + env);
    const TrainSummary s = train(c, quiet(dir));
    EXPECT_TRUE(s.finished) << env;
    const std::string episodes = read(fs::path(dir) / "episodes.csv");
    EXPECT_NE(episodes.find(std::string(env) == "reach-episodic" ? "success" : "paths_created"),
              std::string::npos)
        << env;
    TrainedPolicy policy(dir, 3);
    auto reach = make_env(env, {});
    std::vector<float> obs(static_cast<size_t>(reach->observation_space().size()));
    reach->reset(1, obs);
    const Action action = policy.act(obs, false);
    EXPECT_TRUE(reach->action_space().contains(action.values)) << env;
  }
}

// HER on both reach tasks: a stopped and resumed run (the relabelling bookkeeping travels
// with the replay buffer) gives exactly the uninterrupted run's metrics; HER on an
// environment without goals is refused by name.
TEST(Trainer, SacWithHerResumesExactlyAndNeedsAGoalEnvironment) {
  for (const char* env : {"reach-episodic", "reach-continuing"}) {
    RunConfig c = tiny_sac(env);
    c.sac.her = true;
    c.sac.num_envs = 2;
    c.total_steps = 800;
    const std::string whole = fresh_dir("her_whole"), parts = fresh_dir("her_parts");
    EXPECT_TRUE(train(c, quiet(whole)).finished) << env;
    TrainOptions first = quiet(parts);
    first.stop_after_updates = 5;
    train(c, first);
    EXPECT_TRUE(resume(parts, quiet(parts)).finished) << env;
    EXPECT_EQ(read(fs::path(whole) / "episodes.csv"), read(fs::path(parts) / "episodes.csv"))
        << env;
    EXPECT_EQ(read(fs::path(whole) / "updates.csv"), read(fs::path(parts) / "updates.csv"))
        << env;
    RunConfig off = c;  // and HER changes what is learned
    off.sac.her = false;
    const std::string plain = fresh_dir("her_off");
    train(off, quiet(plain));
    EXPECT_NE(read(fs::path(whole) / "updates.csv"), read(fs::path(plain) / "updates.csv"));
  }
  RunConfig c = tiny_sac("Pendulum-v1");
  c.sac.her = true;
  try {
    train(c, quiet(fresh_dir("her_pendulum")));
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sac.her"), std::string::npos) << e.what();
  }
}

TEST(Trainer, SacRefusesADiscreteEnvironment) {
  RunConfig c = tiny_sac("CartPole-v1");
  EXPECT_THROW(train(c, quiet(fresh_dir("sac_discrete"))), UsageError);
}

TEST(Trainer, RefusesToOverwriteARunAndToResumeNothing) {
  const std::string dir = fresh_dir("refuse");
  RunConfig c = tiny_cartpole();
  c.total_steps = 128;
  train(c, quiet(dir));
  EXPECT_THROW(train(c, quiet(dir)), UsageError);
  const std::string empty = fresh_dir("empty");
  fs::create_directories(empty);
  TrainOptions o = quiet(empty);
  o.resume = true;
  EXPECT_THROW(train(c, o), UsageError);
}

}  // namespace
}  // namespace gammarl::train

namespace gammarl::train {
namespace {

// A non-finite loss or return stops the run (DivergedError, exit 3 in the CLI) before a
// checkpoint of the broken state is written, and no summary.toml marks it finished.
TEST(Trainer, DivergenceStopsTheRunAndKeepsTheLastFiniteCheckpoint) {
  RunConfig ppo = tiny_cartpole();
  ppo.ppo.learning_rate = 1e30;
  ppo.checkpoint_every = 1;
  RunConfig sac = tiny_sac();
  sac.sac.learning_rate = 1e3;
  for (const RunConfig& config : {ppo, sac}) {
    const std::string dir = fresh_dir("diverged_" + config.algo);
    try {
      train(config, quiet(dir));
      FAIL() << config.algo << " did not diverge";
    } catch (const DivergedError& e) {
      EXPECT_NE(std::string(e.what()).find("update "), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(fs::path(dir) / "summary.toml")) << config.algo;
  }
}

TEST(Trainer, NonFiniteConfigValuesAreRefusedByName) {
  for (const char* value : {"inf", "-inf", "nan"}) {
    try {
      parse_run_config(std::string("[ppo]\nlearning_rate = ") + value + "\n", "c.toml");
      FAIL() << value;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("ppo.learning_rate"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gammarl::train
