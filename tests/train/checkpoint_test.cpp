#include "gammarl/train/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace gammarl::train {
namespace {
namespace fs = std::filesystem;

TEST(Checkpoint, StateRoundTripKeepsTheNewestAndPointsAtTheLatest) {
  const fs::path dir = fs::temp_directory_path() / "gammarl_checkpoint_test";
  fs::remove_all(dir);
  TrainerState state;
  state.env_steps = 4096;
  state.episodes = 17;
  state.frozen_at_update = 3;
  Rng rng(5);
  rng.next_u64();
  state.sampler = rng.state();
  state.schedule = {{"gamma_lo", 0.61}, {"gamma_hi", 0.97}};
  state.environments = {1, 2, 3, 250};
  state.episodes_csv_size = 1234;
  state.updates_csv_size = 567;
  for (int64_t update : {1, 2, 3}) {
    state.update = update;
    write_checkpoint(
        dir.string(), state,
        [&](const std::string& d) { std::ofstream(d + "/model.pt") << update; }, 2);
  }
  const auto latest = latest_checkpoint(dir.string());
  ASSERT_TRUE(latest);
  EXPECT_EQ(fs::path(*latest).filename(), "update-000003");
  EXPECT_FALSE(fs::exists(dir / "checkpoints" / "update-000001"));
  EXPECT_TRUE(fs::exists(dir / "checkpoints" / "update-000002"));
  EXPECT_TRUE(fs::exists(fs::path(*latest) / "model.pt"));
  const TrainerState back = read_trainer_state(*latest);
  EXPECT_EQ(back.update, 3);
  EXPECT_EQ(back.env_steps, 4096);
  EXPECT_EQ(back.episodes, 17);
  EXPECT_EQ(back.frozen_at_update, 3);
  EXPECT_EQ(back.sampler, state.sampler);
  EXPECT_EQ(back.schedule, state.schedule);
  EXPECT_EQ(back.environments, state.environments);
  EXPECT_EQ(back.episodes_csv_size, 1234);
  EXPECT_EQ(back.updates_csv_size, 567);
}

TEST(Checkpoint, AHalfWrittenCheckpointIsNeverTheLatest) {
  const fs::path dir = fs::temp_directory_path() / "gammarl_checkpoint_partial";
  fs::remove_all(dir);
  TrainerState state;
  state.update = 1;
  write_checkpoint(
      dir.string(), state, [](const std::string&) {}, 2);
  state.update = 2;
  EXPECT_THROW(write_checkpoint(
                   dir.string(), state,
                   [](const std::string&) { throw std::runtime_error("disk full"); }, 2),
               std::runtime_error);
  EXPECT_EQ(fs::path(*latest_checkpoint(dir.string())).filename(), "update-000001");
  EXPECT_FALSE(latest_checkpoint((dir / "nothing").string()));
}

TEST(Checkpoint, RejectsAFileThatIsNotACheckpoint) {
  const fs::path dir = fs::temp_directory_path() / "gammarl_checkpoint_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "state.bin") << "not a checkpoint at all";
  EXPECT_THROW(read_trainer_state(dir.string()), std::runtime_error);
}

}  // namespace
}  // namespace gammarl::train
