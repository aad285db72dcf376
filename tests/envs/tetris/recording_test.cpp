#include "gammarl/envs/tetris/recording.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"
#include "gammarl/envs/tetris/game.hpp"
#include "gammarl/envs/tetris/heuristic.hpp"
#include "gammarl/envs/tetris/tetris_env.hpp"

namespace gammarl::tetris {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gammarl_test_" + name)).string();
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string load_error(const std::string& text) {
  const std::string path = temp_path("bad.toml");
  write_file(path, text);
  try {
    load_recording(path);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Recording, SaveLoadRoundTrip) {
  Recording recording;
  TetrisRules rules;
  rules.width = 8;
  rules.generator = Generator::bag7;
  rules.line_rewards = {0, 1.5, 3, 5, 8};
  recording.rules = rules.to_options();
  recording.seed = 123456789;
  recording.agent = "heuristic";
  recording.actions = {0, 35, 17, 4};
  recording.lines_cleared = 3;
  recording.pieces_placed = 4;
  const std::string path = temp_path("roundtrip.toml");
  save_recording(recording, path);
  const Recording loaded = load_recording(path);
  EXPECT_EQ(loaded.rules, recording.rules);
  EXPECT_EQ(loaded.seed, recording.seed);
  EXPECT_EQ(loaded.agent, recording.agent);
  EXPECT_EQ(loaded.actions, recording.actions);
  EXPECT_EQ(loaded.lines_cleared, 3);
  EXPECT_EQ(loaded.pieces_placed, 4);
  const TetrisRules back = TetrisRules::from_options(loaded.rules);
  EXPECT_EQ(back.width, 8);
  EXPECT_EQ(back.generator, Generator::bag7);
  EXPECT_EQ(back.line_rewards, rules.line_rewards);
}

TEST(Recording, MalformedFilesNameTheProblem) {
  const std::string header = "format = \"gammarl-tetris-recording\"\nversion = 1\n";
  const std::string good_rest =
      "lines_cleared = 0\npieces_placed = 0\nactions = [1]\n[rules]\nwidth = \"10\"\n";
  EXPECT_NE(load_error("this is = = not toml").find("line 1"), std::string::npos);
  EXPECT_NE(load_error("format = \"other\"\n").find("field 'format'"), std::string::npos);
  EXPECT_NE(load_error(header + good_rest).find("field 'seed' is missing"), std::string::npos);
  EXPECT_NE(
      load_error(header +
                 "seed = 1\nlines_cleared = 0\npieces_placed = 0\nactions = [1, 36]\n[rules]\n")
          .find("field 'actions[1]' must be an integer in [0, 36)"),
      std::string::npos);
  EXPECT_NE(
      load_error(
          header +
          "seed = 1\nlines_cleared = 0\npieces_placed = 0\nactions = []\n[rules]\nwidth = 10\n")
          .find("field 'rules.width' must be a string"),
      std::string::npos);
  EXPECT_EQ(load_error(header + "seed = 1\n" + good_rest), "");
  // The actions allowed depend on the width (4 x 12 on a 12-wide board), so rules come first.
  const std::string wide = header + "seed = 1\nlines_cleared = 0\npieces_placed = 0\n";
  EXPECT_EQ(load_error(wide + "actions = [47]\n[rules]\nwidth = \"12\"\n"), "");
  EXPECT_NE(
      load_error(wide + "actions = [48]\n[rules]\nwidth = \"12\"\n")
          .find("field 'actions[0]' must be an integer in [0, 48), the actions of a board 12 wide"),
      std::string::npos);
  EXPECT_NE(load_error(wide + "actions = [1]\n[rules]\nwidth = \"17\"\n").find("'width' = '17'"),
            std::string::npos);
}

}  // namespace
}  // namespace gammarl::tetris

namespace gammarl::tetris {
namespace {

// A heuristic game recorded with its step hashes, as `gammarl play --record` writes it.
Recording recorded_game(const TetrisRules& rules, uint64_t seed) {
  TetrisEnv env(rules);
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(seed, obs);
  Recording r;
  r.rules = rules.to_options();
  r.seed = seed;
  while (!env.episode_over()) {
    const int action = heuristic_action(env.game().board(), env.game().current());
    const StepResult s = env.step(Action::discrete(action), obs);
    r.actions.push_back(action);
    r.step_hashes.push_back(step_hash(env.game(), s.reward, s.terminated, s.truncated));
  }
  r.lines_cleared = env.game().lines_cleared();
  r.pieces_placed = env.game().pieces_placed();
  r.ended = true;
  return r;
}

std::string replay_error(const Recording& r) {
  try {
    replay_recording(r, "game.toml");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Recording, ReplayChecksEveryStepAndNamesTheFirstThatDiffers) {
  TetrisRules rules;
  rules.max_pieces = 60;
  const Recording good = recorded_game(rules, 7);
  ASSERT_GT(good.lines_cleared, 0);
  EXPECT_EQ(replay_error(good), "");
  const std::string path = temp_path("hashed.toml");
  save_recording(good, path);
  EXPECT_EQ(replay_error(load_recording(path)), "");  // the hashes survive the file

  Recording last_action = good;  // the last action changed: totals may still agree
  last_action.actions.back() = (last_action.actions.back() + 1) % num_actions(10);
  EXPECT_NE(replay_error(last_action).find(fmt::format("step {}", good.actions.size() - 1)),
            std::string::npos)
      << replay_error(last_action);

  Recording rewards = good;  // other line rewards: the same boards, other rewards
  TetrisRules richer = rules;
  richer.line_rewards = {0, 2, 3, 5, 8};
  rewards.rules = richer.to_options();
  EXPECT_NE(replay_error(rewards).find("step "), std::string::npos) << replay_error(rewards);

  Recording longer = good;  // a raised cap: the game would go on after the last action
  TetrisRules more = rules;
  more.max_pieces = 61;
  longer.rules = more.to_options();
  EXPECT_NE(replay_error(longer), "");
}

uint64_t fingerprint(const std::vector<uint64_t>& values) {
  return checksum(
      {reinterpret_cast<const uint8_t*>(values.data()), values.size() * sizeof(uint64_t)});
}

// At width 10 the seed's 36 actions keep their indices and meaning (saved runs, recordings
// and the decisive study depend on them) now that wider boards have more shifts (issue 33,
// defect 6). The fingerprints are of games played before that change.
TEST(Recording, Width10GamesAreThoseOfTheSeedActionSet) {
  TetrisRules rules;
  rules.max_pieces = 300;
  const Recording heuristic = recorded_game(rules, 7);
  EXPECT_EQ(heuristic.lines_cleared, 118);
  EXPECT_EQ(fingerprint({heuristic.actions.begin(), heuristic.actions.end()}),
            14434295038316879405u);
  EXPECT_EQ(fingerprint(heuristic.step_hashes), 582325819601474400u);
  // Random actions play every index, on stacks of every height, through several games.
  TetrisEnv env;
  std::vector<float> obs(static_cast<size_t>(env.observation_space().size()));
  env.reset(11, obs);
  Rng actions(99);
  std::vector<uint64_t> hashes;
  for (int t = 0; t < 3000; ++t) {
    if (env.episode_over()) env.reset(std::nullopt, obs);
    const StepResult s = env.step(Action::discrete(actions.uniform_int(num_actions(10))), obs);
    hashes.push_back(step_hash(env.game(), s.reward, s.terminated, s.truncated));
  }
  EXPECT_EQ(fingerprint(hashes), 12997697386773106451u);
}

}  // namespace
}  // namespace gammarl::tetris
