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

// An owner that reads nothing says it takes no options, not an empty "known options:" list.
TEST(Options, AnOwnerWithNoOptionsSaysSo) {
  const Options options{{"width", "12"}};
  OptionReader reader(options, "custom-env");
  EXPECT_EQ(error_of([&] { reader.finish(); }),
            "custom-env: unknown option 'width'; custom-env takes no options");
}

TEST(Registry, UnknownEnvironmentListsRegisteredOnes) {
  EXPECT_EQ(error_of([] { make_env("tetriss"); }),
            "unknown environment 'tetriss'; registered: tetris, CartPole-v1, Pendulum-v1, "
            "reach-episodic, reach-continuing, chain");
  EXPECT_THROW(make_env("CartPole-v1", {{"length", "2"}}), UsageError);
  EXPECT_THROW(make_env("tetris", {{"width", "3"}}), UsageError);
}

TEST(Registry, AddingANameTwiceFails) {
  EnvRegistry registry;
  registry.add({"x", "", [](const Options&) { return make_env("CartPole-v1"); }});
  EXPECT_THROW(registry.add({"x", "", [](const Options&) { return make_env("chain"); }}),
               std::invalid_argument);
  EXPECT_THROW(registry.add({"y", "", nullptr}), std::invalid_argument);
  EXPECT_THROW(registry.add({"", "", [](const Options&) { return make_env("chain"); }}),
               std::invalid_argument);
  EXPECT_NE(registry.make("x"), nullptr);
}

// register_env puts an environment where make_env (the trainer, eval, the CLI) finds it; the
// built-in registry is left as it was, and a built-in name cannot be taken over.
TEST(Registry, RegisteredEnvironmentsAreBuiltByNameEverywhere) {
  register_env({"test-short-chain", "a chain of 3",
                [](const Options& o) {
                  Options with = o;
                  with.emplace("length", "3");
                  return EnvRegistry::builtin().make("chain", with);
                }});
  EXPECT_EQ(make_env("test-short-chain")->observation_space().size(), 3);
  EXPECT_EQ(EnvRegistry::builtin().find("test-short-chain"), nullptr);
  EXPECT_EQ(EnvRegistry::global().find("test-short-chain")->description, "a chain of 3");
  EXPECT_THROW(register_env({"test-short-chain", "", [](const Options&) { return make_env("chain"); }}),
               std::invalid_argument);
  EnvRegistry::global().add_or_replace(
      {"test-short-chain", "a chain of 4", [](const Options&) {
         return EnvRegistry::builtin().make("chain", {{"length", "4"}});
       }});
  EXPECT_EQ(make_env("test-short-chain")->observation_space().size(), 4);
  EXPECT_THROW(EnvRegistry::global().add_or_replace(
                   {"chain", "", [](const Options&) { return make_env("CartPole-v1"); }}),
               std::invalid_argument);
  EXPECT_EQ(make_env("chain")->observation_space().size(), 5);
}


TEST(OptionRecorder, RecordsWhatTheReadsCheckOnlyWhileItLives) {
  const Options none;
  {
    OptionReader outside(none, "x");
    outside.get_int("before", 1, 0, 9, "not recorded");
  }
  OptionRecorder recorder;
  OptionReader r(none, "x");
  r.get_int("n", 3, 1, 8, "a count");
  r.get_int("cap", 5, 0, int64_t{1} << 40, "no upper limit");
  r.get_double("rate", 0.5, 0.0, 1.0, "a rate");
  r.get_choice("mode", "a", {"a", "b"}, "a mode");
  r.get_bool("flag", true, "a flag");
  r.get_doubles("pair", {1, 2}, "two numbers");
  r.get_int("n", 3, 1, 8, "read twice, listed once");
  const auto& o = recorder.options();
  ASSERT_EQ(o.size(), 6u);
  EXPECT_EQ(o[0].key, "n");
  EXPECT_EQ(o[0].type, "integer");
  EXPECT_EQ(o[0].default_value, "3");
  EXPECT_EQ(o[0].allowed, "an integer in [1, 8]");
  EXPECT_EQ(o[0].doc, "a count");
  EXPECT_EQ(o[1].allowed, "an integer >= 0");
  EXPECT_EQ(o[2].allowed, "a number in [0, 1]");
  EXPECT_EQ(o[3].allowed, "one of a, b");
  EXPECT_EQ(o[4].default_value, "true");
  EXPECT_EQ(o[5].default_value, "1,2");
  // The text listed as allowed is the text a bad value's error gives.
  Options bad{{"n", "9"}};
  EXPECT_NE(error_of([&] { OptionReader(bad, "x").get_int("n", 3, 1, 8); })
                .find("expected an integer in [1, 8]"),
            std::string::npos);
}

// What `gammarl envs NAME` lists is what each environment accepts: every option it reads is
// listed with a doc line, each listed default is accepted when given explicitly, and a key
// that is not listed is refused.
TEST(OptionRecorder, EveryRegisteredEnvironmentListsEveryOptionItReads) {
  const EnvRegistry& registry = EnvRegistry::builtin();
  for (const auto& name : registry.names()) {
    std::vector<OptionInfo> listed;
    {
      OptionRecorder recorder;
      registry.make(name);
      listed = recorder.options();
    }
    Options defaults;
    for (const OptionInfo& o : listed) {
      EXPECT_FALSE(o.doc.empty()) << name << ": option '" << o.key << "' has no doc line";
      EXPECT_FALSE(o.allowed.empty()) << name << ": " << o.key;
      if (!o.default_value.empty()) defaults[o.key] = o.default_value;
    }
    EXPECT_NO_THROW(registry.make(name, defaults)) << name;
    EXPECT_NE(error_of([&] { registry.make(name, {{"no_such_option", "1"}}); }).find("unknown option"),
              std::string::npos)
        << name;
  }
}

}  // namespace
}  // namespace gammarl
