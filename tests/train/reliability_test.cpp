// What a run folder promises when files are damaged, edited, lost or cannot be written
// (docs/reliability.md): checkpoints verify their manifest and fall back to the newest
// intact one; a resume refuses CSVs and configs that changed since the checkpoint; a new
// run never writes among other files.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/train/checkpoint.hpp"
#include "tiny_runs.hpp"
#include "gammarl/train/csv_log.hpp"
#include "gammarl/train/resources.hpp"
#include "gammarl/train/trainer.hpp"

namespace gammarl::train {
namespace {
namespace fs = std::filesystem;
using namespace tiny;

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gammarl_reliability_" + name);
  fs::remove_all(dir);
  return dir.string();
}


void flip_bit(const fs::path& path, size_t byte) {
  std::string bytes = read(path);
  ASSERT_FALSE(bytes.empty()) << path;
  bytes[byte % bytes.size()] ^= 0x10;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}




std::string checkpoint(const std::string& run, int update) {
  return (fs::path(run) / "checkpoints" / fmt::format("update-{:06d}", update)).string();
}

// Every file of a checkpoint (PPO's and SAC's, the replay buffer included) is covered: one
// flipped bit anywhere in it is found.
TEST(Reliability, AFlippedBitInAnyCheckpointFileIsFound) {
  for (const RunConfig& config : {tiny_cartpole(), tiny_sac()}) {
    const std::string run = fresh_dir("bits_" + config.algo);
    train(config, quiet(run, 2));
    const std::string dir = checkpoint(run, 2);
    ASSERT_EQ(verify_checkpoint(dir), "");
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string original = read(entry.path());
      for (size_t byte : {size_t{0}, original.size() / 2, original.size() - 1}) {
        flip_bit(entry.path(), byte);
        EXPECT_NE(verify_checkpoint(dir), "") << entry.path() << " byte " << byte;
        std::ofstream(entry.path(), std::ios::binary | std::ios::trunc) << original;
      }
      ++files;
    }
    EXPECT_GE(files, config.algo == "sac" ? 5 : 4);  // state, manifest, learner files
    EXPECT_EQ(verify_checkpoint(dir), "");
    fs::remove(fs::path(dir) / "manifest.txt");
    EXPECT_NE(verify_checkpoint(dir), "");
  }
}

TEST(Reliability, ADamagedNewestCheckpointGivesWayToTheNewestIntactOne) {
  const std::string whole = fresh_dir("fallback_whole"), run = fresh_dir("fallback");
  train(tiny_cartpole(), quiet(whole));
  train(tiny_cartpole(), quiet(run, 4));  // checkpoints at updates 2 and 4
  flip_bit(fs::path(checkpoint(run, 4)) / "model.pt", 100);
  EXPECT_EQ(*latest_checkpoint(run), checkpoint(run, 2));
  // Resuming from update 2 still gives exactly the uninterrupted run.
  EXPECT_TRUE(resume(run, quiet(run)).finished);
  EXPECT_EQ(read(fs::path(whole) / "episodes.csv"), read(fs::path(run) / "episodes.csv"));
  EXPECT_EQ(read(fs::path(whole) / "updates.csv"), read(fs::path(run) / "updates.csv"));

  const std::string none = fresh_dir("fallback_none");
  train(tiny_cartpole(), quiet(none, 4));
  flip_bit(fs::path(checkpoint(none, 4)) / "state.bin", 20);
  flip_bit(fs::path(checkpoint(none, 2)) / "model.pt", 20);
  try {
    latest_checkpoint(none);
    FAIL() << "no checkpoint is intact";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no intact checkpoint"), std::string::npos) << message;
    EXPECT_NE(message.find("update-000004"), std::string::npos) << message;
    EXPECT_NE(message.find("model.pt"), std::string::npos) << message;
  }
}

TEST(Reliability, ResumeRefusesCsvsThatAreShorterOrEditedSinceTheCheckpoint) {
  const std::string emptied = fresh_dir("csv_emptied");
  train(tiny_cartpole(), quiet(emptied, 2));
  std::ofstream(fs::path(emptied) / "episodes.csv", std::ios::trunc);
  EXPECT_THROW(resume(emptied, quiet(emptied)), UsageError);

  const std::string edited = fresh_dir("csv_edited");
  train(tiny_cartpole(), quiet(edited, 2));
  std::string text = read(fs::path(edited) / "updates.csv");
  text[text.find('\n') + 1] = '7';  // the first row's update number
  std::ofstream(fs::path(edited) / "updates.csv", std::ios::trunc) << text;
  try {
    resume(edited, quiet(edited));
    FAIL() << "an edited updates.csv was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("updates.csv"), std::string::npos) << e.what();
  }
}

TEST(Reliability, ResumeRefusesAnEditedConfigUnlessAllowed) {
  const std::string run = fresh_dir("config_edited");
  train(tiny_cartpole(), quiet(run, 2));
  std::string text = read(fs::path(run) / "config.toml");
  const size_t at = text.find("epochs = 2");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "epochs = 3");
  std::ofstream(fs::path(run) / "config.toml", std::ios::trunc) << text;
  try {
    resume(run, quiet(run));
    FAIL() << "an edited config.toml was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("ppo.epochs: 2 -> 3"), std::string::npos) << e.what();
  }
  TrainOptions allowed = quiet(run);
  allowed.allow_config_change = true;
  EXPECT_TRUE(resume(run, allowed).finished);

  // A line deleted from config.toml is a change (the field falls back to its default)...
  const std::string deleted = fresh_dir("config_deleted");
  RunConfig c = tiny_cartpole();
  c.ppo.epochs = 3;  // not the default
  train(c, quiet(deleted, 2));
  text = read(fs::path(deleted) / "config.toml");
  const size_t line = text.find("epochs = 3");
  ASSERT_NE(line, std::string::npos);
  text.erase(line, text.find('\n', line) + 1 - line);
  std::ofstream(fs::path(deleted) / "config.toml", std::ios::trunc) << text;
  EXPECT_THROW(resume(deleted, quiet(deleted)), UsageError);
  // ...but a field the recorded config lacks (one a newer gammarl added, at its default)
  // is not.
  const std::string recorded = to_toml(tiny_cartpole());
  std::string older = recorded;
  const size_t field = older.find("stop_at_freeze = ");
  ASSERT_NE(field, std::string::npos);
  older.erase(field, older.find('\n', field) + 1 - field);
  EXPECT_TRUE(config_changes(older, recorded).empty());
  EXPECT_EQ(config_changes(recorded, to_toml(c)), std::vector<std::string>{"ppo.epochs: 2 -> 3"});
}

TEST(Reliability, SacRefusesALostReplayBufferUnlessWithoutReplay) {
  const std::string run = fresh_dir("replay_lost");
  train(tiny_sac(), quiet(run, 4));
  for (int update : {2, 4}) fs::remove(fs::path(checkpoint(run, update)) / "replay.bin");
  try {
    resume(run, quiet(run));
    FAIL() << "a checkpoint without its replay buffer was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("replay.bin is missing"), std::string::npos) << e.what();
  }
  TrainOptions inexact = quiet(run);
  inexact.without_replay = true;
  EXPECT_TRUE(resume(run, inexact).finished);
}

TEST(Reliability, ARunStoppedBeforeItsFirstCheckpointStartsAfresh) {
  const std::string whole = fresh_dir("afresh_whole"), run = fresh_dir("afresh");
  train(tiny_cartpole(), quiet(whole));
  train(tiny_cartpole(), quiet(run, 1));
  fs::remove_all(fs::path(run) / "checkpoints");  // as if killed before the first one
  std::ofstream(fs::path(run) / "episodes.csv", std::ios::app) << "half a row";
  EXPECT_TRUE(resume(run, quiet(run)).finished);
  EXPECT_EQ(read(fs::path(whole) / "episodes.csv"), read(fs::path(run) / "episodes.csv"));
}

TEST(Reliability, ANewRunNeedsANewOrEmptyFolder) {
  const std::string busy = fresh_dir("busy");
  fs::create_directories(busy);
  std::ofstream(fs::path(busy) / "notes.txt") << "someone's file";
  EXPECT_THROW(train(tiny_cartpole(), quiet(busy)), UsageError);
  EXPECT_EQ(read(fs::path(busy) / "notes.txt"), "someone's file");
  EXPECT_FALSE(fs::exists(fs::path(busy) / "config.toml"));
  EXPECT_THROW(train(tiny_cartpole(), quiet("/")), UsageError);
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    EXPECT_THROW(train(tiny_cartpole(), quiet(home)), UsageError);
  }
  const std::string empty = fresh_dir("empty_ok");
  fs::create_directories(empty);
  EXPECT_TRUE(train(tiny_cartpole(), quiet(empty)).finished);
}

// A library caller's config is validated as a file's is, before the run folder exists; the
// error names the field (issue 33, item 5).
TEST(Reliability, ALibraryConfigIsValidatedBeforeTheFolderIsMade) {
  const std::string dir = fresh_dir("validated_first");
  auto refused = [&](RunConfig c, const std::string& field) {
    try {
      train(c, quiet(dir));
      ADD_FAILURE() << field << " accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir)) << field << ": the folder was made";
  };
  RunConfig c = tiny_cartpole();
  c.ppo.num_envs = -1;
  refused(c, "ppo.num_envs");
  c = tiny_cartpole();
  c.discount.kind = "adaptve";
  refused(c, "discount.kind");
  c = tiny_cartpole();
  c.discount.gamma = 1.5;  // unused by the adaptive rule, still a mistake
  c.discount.kind = "adaptive";
  refused(c, "discount.gamma");
  c = tiny_cartpole();
  c.torch_threads = 100000;
  refused(c, "run.torch_threads");
  c = tiny_cartpole();
  c.env_options["width"] = "12";
  refused(c, "env.width");
}

// Where a bad value came from: the --set that gave it, else the file.
TEST(Reliability, AnOverridesErrorNamesTheOverride) {
  try {
    parse_run_config("[run]\nenv = \"CartPole-v1\"\n", "c.toml", {"discount.gamma=1.5"});
    ADD_FAILURE() << "discount.gamma = 1.5 accepted";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set 'discount.gamma=1.5': discount.gamma = 1.5", 0), 0u)
        << e.what();
  }
  try {
    parse_run_config("[run]\nenv = \"CartPole-v1\"\n[discount]\ngamma = 1.5\n", "c.toml", {});
    ADD_FAILURE() << "discount.gamma = 1.5 accepted";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("c.toml: discount.gamma = 1.5", 0), 0u) << e.what();
  }
  try {
    parse_run_config("[run]\nenv = \"CartPole-v1\"\n", "c.toml", {"env.width=12"});
    ADD_FAILURE() << "env.width accepted on CartPole";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--set 'env.width=12'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown option 'width'; known options: action_noise, force_noise, max_steps, tau"),
              std::string::npos)
        << e.what();
  }
}

// /dev/full fails every write with ENOSPC, like a full disk.
TEST(Reliability, AWriteToAFullDiskIsAnErrorNamingThePath) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  try {
    CsvLog log("/dev/full", {"a", "b"});
    FAIL() << "writing to /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(Reliability, AtomicWritesReadBackAndLeaveNoTemporary) {
  const fs::path dir = fresh_dir("atomic");
  fs::create_directories(dir);
  write_file_atomically(dir / "a.txt", std::string_view("first"));
  write_file_atomically(dir / "a.txt", std::string_view("second"));
  EXPECT_EQ(read(dir / "a.txt"), "second");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  EXPECT_THROW(write_file_atomically(dir / "missing" / "a.txt", std::string_view("x")), IoError);
  EXPECT_THROW(read_file(dir / "nothing.bin"), IoError);
}

}  // namespace
}  // namespace gammarl::train

namespace gammarl::train {
namespace {

TEST(Reliability, ThreadCountsAndSizesBeyondTheMachineAreRefusedByName) {
  RunConfig c = tiny_cartpole();
  c.torch_threads = 1000;
  try {
    check_resources(c, 4, 2, 1 << 16, int64_t{1} << 40);
    FAIL() << "1000 torch threads accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("run.torch_threads = 1000"), std::string::npos) << e.what();
  }
  c.torch_threads = 1;
  c.env_threads = max_threads() + 1;
  EXPECT_THROW(check_resources(c, 4, 2, 1 << 16, int64_t{1} << 40), UsageError);
  c.env_threads = 1;
  EXPECT_NO_THROW(check_resources(c, 4, 2, 1 << 16, int64_t{1} << 30));

  RunConfig sac = tiny_sac();
  sac.sac.buffer_size = int64_t{1} << 30;  // 2^30 rows of (2 x 3 + 1 + 2) floats: ~72 GiB
  try {
    check_resources(sac, 3, 1, 1 << 16, int64_t{8} << 30);
    FAIL() << "a 72 GiB replay buffer accepted in 8 GiB";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sac.buffer_size = 1073741824"), std::string::npos)
        << e.what();
  }
  sac.sac.buffer_size = 1000;
  sac.sac.num_envs = 100000;  // 100 000 environments of 1 MiB each: ~98 GiB
  try {
    check_resources(sac, 3, 1, 1 << 20, int64_t{8} << 30);
    FAIL() << "100 000 environments accepted in 8 GiB";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sac.num_envs = 100000"), std::string::npos) << e.what();
  }
  sac.sac.num_envs = 4;
  sac.sac.hidden = {1 << 20, 1 << 20};  // 2^40 weights per layer pair
  EXPECT_THROW(check_resources(sac, 3, 1, 1 << 16, int64_t{8} << 30), UsageError);
}

}  // namespace
}  // namespace gammarl::train
