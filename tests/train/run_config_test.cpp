#include "gammarl/train/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gammarl/core/error.hpp"
#include "gammarl/envs/manipulator/arm_model.hpp"

namespace gammarl::train {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_run_config(text, "test.toml", overrides);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, ReadsFieldsAndEnvOptions) {
  const RunConfig c = parse_run_config(R"(
[run]
env = "tetris"
seed = 7
[ppo]
clip = 0.1
learning_rate = 1
[network]
hidden = [32, 16]
[discount]
kind = "fixed"
gamma = 0.75
[env]
max_pieces = 500
generator = "bag7"
)",
                                       "test.toml");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_DOUBLE_EQ(c.ppo.clip, 0.1);
  EXPECT_DOUBLE_EQ(c.ppo.learning_rate, 1.0);  // an integer is accepted as a number
  EXPECT_EQ(c.network.hidden, (std::vector<int64_t>{32, 16}));
  EXPECT_EQ(c.discount.kind, "fixed");
  EXPECT_EQ(c.env_options.at("max_pieces"), "500");
  EXPECT_EQ(c.env_options.at("generator"), "bag7");
  EXPECT_EQ(c.ppo.epochs, 4);  // default kept
}

// Issue 37: a config that names no schedule trains at a fixed 0.99, as every peer does; the
// paper's rule and the other controllers are asked for by name.
TEST(RunConfig, TheDefaultDiscountIsAFixedPointNineNine) {
  const RunConfig c = parse_run_config("", "empty");
  EXPECT_EQ(c.discount.kind, "fixed");
  EXPECT_EQ(c.discount.gamma, 0.99);
  const auto controller = discount::make_controller(c.discount);
  EXPECT_EQ(controller->kind(), "fixed");
  EXPECT_EQ(controller->gamma(), 0.99);
  EXPECT_TRUE(controller->measured().empty());  // no probe critics to pay for
}

TEST(RunConfig, OverridesUseTomlSyntaxAndBareWords) {
  const RunConfig c = parse_run_config("[run]\nseed = 1\n", "test.toml",
                                       {"ppo.clip=0.3", "discount.kind=progressive",
                                        "network.hidden=[8]", "env.max_pieces=50", "run.seed=9"});
  EXPECT_DOUBLE_EQ(c.ppo.clip, 0.3);
  EXPECT_EQ(c.discount.kind, "progressive");
  EXPECT_EQ(c.network.hidden, std::vector<int64_t>{8});
  EXPECT_EQ(c.env_options.at("max_pieces"), "50");
  EXPECT_EQ(c.seed, 9u);
}

TEST(RunConfig, ErrorsNameTheFieldTheValueAndWhatIsAllowed) {
  EXPECT_EQ(error_of("[ppo]\nclip = \"wide\"\n"),
            "test.toml: ppo.clip = 'wide' is invalid: expected a number");
  EXPECT_EQ(error_of("[ppo]\nepochs = 1.5\n"),
            "test.toml: ppo.epochs = 1.5 is invalid: expected an integer");
  EXPECT_NE(error_of("[ppo]\nclipp = 0.2\n").find("unknown field 'ppo.clipp'; [ppo] has: "),
            std::string::npos);
  EXPECT_NE(error_of("[optimiser]\nlr = 1\n").find("unknown section [optimiser]"),
            std::string::npos);
  EXPECT_NE(error_of("[run\n").find("test.toml: line 1"), std::string::npos);
  EXPECT_EQ(error_of("[run]\ntotal_steps = 0\n"),
            "test.toml: run.total_steps = 0 is invalid: expected a positive integer");
  EXPECT_EQ(error_of("", {"clip=0.2"}), "--set 'clip=0.2' is not of the form section.key=value");
}

TEST(RunConfig, ResolvedTomlReadsBackToTheSameConfig) {
  RunConfig c;
  c.seed = 42;
  c.ppo.clip = 0.125;
  c.ppo.learning_rate = 3e-4;
  c.network.torso = "cnn";
  c.discount.kind = "adaptive";
  c.discount.step = 0.005;
  c.env_options = {{"max_pieces", "300"}};
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("clip = 0.125"), std::string::npos);
  EXPECT_NE(text.find("# surrogate clipping range"),
            std::string::npos);  // one doc comment per field
  const RunConfig back = parse_run_config(text, "resolved.toml");
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(back.seed, 42u);
  EXPECT_DOUBLE_EQ(back.ppo.learning_rate, 3e-4);
  EXPECT_EQ(back.env_options, c.env_options);
}

// Strings are written escaped: a path with a quote, a backslash or a tab reads back as it was.
TEST(RunConfig, StringsWithQuotesBackslashesAndTabsRoundTrip) {
  // A real file at that path: reading a config builds its environment (issue 33, item 5).
  const std::filesystem::path dir = "/tmp/a \"quoted\" dir\\with\tTAB";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "arm.xml") << manipulator::default_arm_mjcf();
  RunConfig c;
  c.env = "reach-episodic";
  c.env_options = {{"model", (dir / "arm.xml").string()}};
  const std::string text = to_toml(c);
  const RunConfig back = parse_run_config(text, "resolved.toml");
  EXPECT_EQ(back.env_options.at("model"), c.env_options.at("model"));
  EXPECT_EQ(to_toml(back), text);
}

}  // namespace
}  // namespace gammarl::train
