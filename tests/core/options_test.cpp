#include "gammarl/core/options.hpp"

#include <gtest/gtest.h>

#include "gammarl/core/error.hpp"
#include "gammarl/core/registry.hpp"

namespace gammarl {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Options, ParsesKeyValue) {
  Options options;
  parse_option("width=12", options);
  parse_option("line_rewards=0,1,2,3,4", options);
  EXPECT_EQ(options.at("width"), "12");
  EXPECT_EQ(options.at("line_rewards"), "0,1,2,3,4");
  EXPECT_THROW(parse_option("width", options), UsageError);
  EXPECT_THROW(parse_option("=3", options), UsageError);
}

TEST(Options, ReaderReturnsValuesAndDefaults) {
  const Options options{{"a", "7"}, {"b", "0.25"}, {"c", "true"}, {"d", "bag7"}, {"e", "1,2"}};
  OptionReader reader(options, "thing");
  EXPECT_EQ(reader.get_int("a", 1, 0, 10), 7);
  EXPECT_DOUBLE_EQ(reader.get_double("b", 1.0, 0.0, 1.0), 0.25);
  EXPECT_TRUE(reader.get_bool("c", false));
  EXPECT_EQ(reader.get_choice("d", "uniform", {"uniform", "bag7"}), "bag7");
  EXPECT_EQ(reader.get_doubles("e", {0, 0}), (std::vector<double>{1, 2}));
  EXPECT_EQ(reader.get_int("missing", 42, 0, 100), 42);
  EXPECT_NO_THROW(reader.finish());
}

TEST(Options, ErrorsNameOwnerKeyValueAndWhatIsAllowed) {
  const Options options{{"width", "abc"}, {"gen", "bag8"}, {"list", "1,x"}, {"big", "99"}};
  OptionReader reader(options, "tetris");
  EXPECT_EQ(error_of([&] { reader.get_int("width", 10, 4, 16); }),
            "tetris: option 'width' = 'abc' is invalid: expected an integer in [4, 16]");
  EXPECT_EQ(error_of([&] { reader.get_int("big", 10, 4, 16); }),
            "tetris: option 'big' = '99' is invalid: expected an integer in [4, 16]");
  EXPECT_EQ(error_of([&] {
              reader.get_choice("gen", "uniform", {"uniform", "bag7"});
            }),
            "tetris: option 'gen' = 'bag8' is invalid: expected one of uniform, bag7");
  EXPECT_EQ(error_of([&] {
              reader.get_doubles("list", {0, 0});
            }),
            "tetris: option 'list' = '1,x' is invalid: expected 2 comma-separated numbers");
}

TEST(Options, UnknownKeyListsKnownOnes) {
  const Options options{{"widht", "10"}};
  OptionReader reader(options, "tetris");
  reader.get_int("width", 10, 4, 16);
  reader.get_int("height", 20, 4, 40);
  EXPECT_EQ(error_of([&] { reader.finish(); }),
            "tetris: unknown option 'widht'; known options: height, width");
}

TEST(Registry, UnknownEnvironmentListsRegisteredOnes) {
  EXPECT_EQ(error_of([] { make_env("tetriss"); }),
            "unknown environment 'tetriss'; registered: tetris, CartPole-v1, Pendulum-v1, "
            "reach-episodic, reach-continuing");
  EXPECT_THROW(make_env("CartPole-v1", {{"length", "2"}}), UsageError);
  EXPECT_THROW(make_env("tetris", {{"width", "3"}}), UsageError);
}

TEST(Registry, AddingANameTwiceFails) {
  EnvRegistry registry;
  registry.add({"x", "", [](const Options&) { return make_env("CartPole-v1"); }});
  EXPECT_THROW(registry.add({"x", "", nullptr}), std::invalid_argument);
  EXPECT_NE(registry.make("x"), nullptr);
}

}  // namespace
}  // namespace gammarl
