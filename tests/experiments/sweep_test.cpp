// Sweep files, an interrupted and resumed sweep of real `gammarl train` processes, and the
// report of a finished sweep.
#include "gammarl/experiments/sweep.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "gammarl/core/error.hpp"
#include "gammarl/experiments/report.hpp"

#ifndef GAMMARL_BINARY
#error "GAMMARL_BINARY must name the gammarl program"
#endif
#ifndef GAMMARL_SCRIPTS_DIR
#error "GAMMARL_SCRIPTS_DIR must name scripts/"
#endif

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

const char* kSweep = R"([sweep]
name = "tiny"
config = "tiny.toml"
strategies = ["fixed-0.9", "adaptive"]
seeds = [1, 2]
metric = "return"
set = ["run.env_threads=1"]
[scale.quick]
set = ["run.total_steps=768"]
)";

// 6 PPO updates of 4 CartPole envs x 32 steps, checkpoints every 2.
const char* kTinyConfig = R"([run]
env = "CartPole-v1"
checkpoint_every = 2
[ppo]
rollout_steps = 32
epochs = 2
minibatches = 2
[network]
hidden = [16]
)";

std::string error_of(const std::string& text) {
  try {
    parse_sweep(text, "s.toml");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fixture(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gammarl_sweep_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << kTinyConfig;
  std::ofstream(dir / "sweep.toml") << kSweep;
  return dir;
}

SweepOptions options_for(const fs::path& out) {
  SweepOptions o;
  o.executable = GAMMARL_BINARY;
  o.out_dir = out.string();
  o.jobs = 2;
  o.progress = false;
  return o;
}

TEST(SweepSpec, StrategiesAndPlan) {
  const SweepSpec spec = parse_sweep(kSweep, "/some/dir/s.toml");
  EXPECT_EQ(spec.config, "/some/dir/tiny.toml");
  ASSERT_EQ(spec.strategies.size(), 2u);
  EXPECT_EQ(spec.strategies[0].overrides,
            (std::vector<std::string>{"discount.kind=fixed", "discount.gamma=0.9"}));
  const auto runs = plan_runs(spec, "quick");
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[1].dir, "fixed-0.9/seed2");
  EXPECT_EQ(runs[1].overrides,
            (std::vector<std::string>{"run.env_threads=1", "run.total_steps=768",
                                      "discount.kind=fixed", "discount.gamma=0.9", "run.seed=2"}));
  EXPECT_THROW(plan_runs(spec, "paper"), UsageError);
  // Two shards split the runs between them, every run exactly once.
  const auto first = shard_runs(runs, 0, 2), second = shard_runs(runs, 1, 2);
  ASSERT_EQ(first.size(), 2u);
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(first[0].dir, "fixed-0.9/seed1");
  EXPECT_EQ(second[0].dir, "fixed-0.9/seed2");
  EXPECT_EQ(first[1].dir, "adaptive/seed1");
  EXPECT_THROW(shard_runs(runs, 2, 2), UsageError);
}

TEST(SweepSpec, BadFilesGetErrorsNamingTheProblem) {
  auto replace = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_NE(
      error_of(replace(kSweep, "\"adaptive\"", "\"greedy\"")).find("unknown strategy 'greedy'"),
      std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "\"fixed-0.9\"", "\"fixed-1.5\"")).find("fixed-1.5"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "metric = \"return\"\n", "")).find("missing field 'metric'"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "seeds = [1, 2]", "seeds = [-1]")).find("seeds must be"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "seeds = [1, 2]", "seeds = [1]\nsedes = [2]"))
                .find("unknown field 'sedes'"),
            std::string::npos);
  EXPECT_NE(
      error_of(replace(kSweep, "[scale.quick]", "[scales.quick]")).find("unknown section [scales]"),
      std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "metric = \"return\"", "metric = \"return\"\ncurve = \"log\""))
                .find("curve"),
            std::string::npos);
  // Two runs in one folder (issue 33: found by the fuzzer): a seed twice, one gamma twice,
  // a folder name that leaves the output folder.
  EXPECT_NE(error_of(replace(kSweep, "seeds = [1, 2]", "seeds = [1, 1]")).find("seed 1 is listed twice"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "\"fixed-0.9\"", "\"fixed-0.9\", \"fixed-0.90\""))
                .find("'fixed-0.9' and 'fixed-0.90' train the same runs"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kSweep, "name = \"tiny\"", "name = \"../../x\"")).find("name = '../../x' is invalid"),
            std::string::npos);
}

TEST(SweepSpec, AdaptiveStrategiesNameTheirCritic) {
  EXPECT_EQ(parse_strategy("adaptive").overrides,
            (std::vector<std::string>{"discount.kind=adaptive", "discount.critic=separate"}));
  EXPECT_EQ(parse_strategy("adaptive-shared").overrides,
            (std::vector<std::string>{"discount.kind=adaptive", "discount.critic=shared",
                                      "discount.warmup=0"}));
  EXPECT_THROW(parse_strategy("adaptive-own"), UsageError);
}

TEST(SweepSpec, FrozenControlNeedsAdaptive) {
  const Strategy control = parse_strategy("frozen-control");
  EXPECT_TRUE(control.gamma_from_adaptive);
  EXPECT_EQ(control.overrides, (std::vector<std::string>{"discount.kind=fixed"}));
  EXPECT_FALSE(parse_strategy("adaptive").gamma_from_adaptive);
  std::string text = kSweep;
  text.replace(text.find("\"adaptive\""), 10, "\"frozen-control\"");
  const std::string error = error_of(text);
  for (const char* part : {"s.toml", "[sweep]", "strategies", "'frozen-control' needs 'adaptive'"})
    EXPECT_NE(error.find(part), std::string::npos) << part << " not in: " << error;
}

// Listed before adaptive in the file, frozen-control still runs after it, seed by seed, without
// a gamma of its own (the sweep adds the adaptive run's at launch).
TEST(SweepSpec, FrozenControlIsPlannedAfterAdaptive) {
  std::string text = kSweep;
  text.replace(text.find("[\"fixed-0.9\", \"adaptive\"]"), 25,
               "[\"frozen-control\", \"fixed-0.9\", \"adaptive\", \"progressive\"]");
  const auto runs = plan_runs(parse_sweep(text, "s.toml"), "quick");
  std::vector<std::string> dirs;
  for (const auto& run : runs) dirs.push_back(run.dir);
  EXPECT_EQ(dirs, (std::vector<std::string>{"fixed-0.9/seed1", "fixed-0.9/seed2", "adaptive/seed1",
                                            "adaptive/seed2", "frozen-control/seed1",
                                            "frozen-control/seed2", "progressive/seed1",
                                            "progressive/seed2"}));
  EXPECT_EQ(runs[4].gamma_from, "adaptive/seed1");
  EXPECT_EQ(runs[5].gamma_from, "adaptive/seed2");
  EXPECT_EQ(runs[5].overrides, (std::vector<std::string>{"run.env_threads=1", "run.total_steps=768",
                                                         "discount.kind=fixed", "run.seed=2"}));
  EXPECT_EQ(runs[2].gamma_from, "");
}

// A strategy of the file's own ([strategy.NAME]): planned like the built-ins, with its overrides
// after the sweep's and the scale's; bad names and unused tables are refused by name.
TEST(SweepSpec, NamedStrategiesOfTheFilesOwn) {
  std::string text = kSweep;
  text.replace(text.find("[\"fixed-0.9\", \"adaptive\"]"), 25, "[\"fixed-0.9\", \"adaptive-z2\"]");
  const std::string table =
      "\n[strategy.adaptive-z2]\nset = [\"discount.kind=adaptive\", \"discount.min_z=2\"]\n";
  const auto runs = plan_runs(parse_sweep(text + table, "s.toml"), "quick");
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[2].dir, "adaptive-z2/seed1");
  EXPECT_EQ(runs[3].overrides,
            (std::vector<std::string>{"run.env_threads=1", "run.total_steps=768",
                                      "discount.kind=adaptive", "discount.min_z=2", "run.seed=2"}));
  auto expect_error = [&](const std::string& sweep, const std::vector<std::string>& parts) {
    const std::string error = error_of(sweep);
    for (const auto& part : parts)
      EXPECT_NE(error.find(part), std::string::npos) << part << " not in: " << error;
  };
  expect_error(kSweep + table, {"[strategy.adaptive-z2] is defined but not in strategies"});
  std::string builtin = text;
  builtin.replace(builtin.find("adaptive-z2\"]"), 11, "progressive");
  expect_error(builtin + "\n[strategy.progressive]\nset = [\"discount.kind=fixed\"]\n",
               {"[strategy.progressive]", "built-in strategy"});
  expect_error(text + "\n[strategy.adaptive-z2]\nset = []\n", {"set is empty"});
  expect_error(text + "\n[strategy.\"Bad Name\"]\nset = [\"discount.kind=fixed\"]\n",
               {"'Bad Name' is invalid"});
  expect_error(text + table + "\n[strategy.adaptive-z2.x]\n", {"unknown field 'x'"});
}

TEST(SweepSpec, SeedListFromTheCommandLine) {
  EXPECT_EQ(parse_seed_list("1-10"), (std::vector<uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(parse_seed_list("1,3,5"), (std::vector<uint64_t>{1, 3, 5}));
  EXPECT_EQ(parse_seed_list("1-4,8"), (std::vector<uint64_t>{1, 2, 3, 4, 8}));
  EXPECT_EQ(parse_seed_list("0"), (std::vector<uint64_t>{0}));
  EXPECT_EQ(parse_seed_list("7-7, 2"), (std::vector<uint64_t>{7, 2}));
  auto error = [](const std::string& text) {
    try {
      parse_seed_list(text);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (const char* bad :
       {"", "1,", "a", "5-3", "1-2-3", "-1", "1.5", "+3", "1,1", "1-3,2", "0-20000", "1 2"}) {
    const std::string e = error(bad);
    EXPECT_NE(e.find(fmt::format("--seeds '{}' is invalid", bad)), std::string::npos)
        << "'" << bad << "': " << e;
    EXPECT_NE(e.find("1-4,8"), std::string::npos) << e;  // what is allowed
  }
  EXPECT_NE(error("5-3").find("runs backwards"), std::string::npos);
  EXPECT_NE(error("1-3,2").find("seed 2 is listed twice"), std::string::npos);
  EXPECT_NE(error("0-20000").find("more than 10000 seeds"), std::string::npos);
}

// Every run stopped after 2 of its 6 updates, then the same sweep again: the same metrics,
// byte for byte, as a sweep that was never interrupted; a third call skips every run.
TEST(Sweep, InterruptedAndResumedEqualsUninterrupted) {
  const fs::path dir = fixture("resume");
  const SweepSpec spec = load_sweep((dir / "sweep.toml").string());
  const SweepResult whole = run_sweep(spec, options_for(dir / "whole"));
  EXPECT_EQ(whole.finished, 4);
  EXPECT_EQ(whole.failed, 0);

  SweepOptions first = options_for(dir / "parts");
  first.stop_after_updates = 2;
  const SweepResult stopped = run_sweep(spec, first);
  EXPECT_EQ(stopped.stopped, 4);
  EXPECT_EQ(stopped.finished, 0);
  const SweepResult resumed = run_sweep(spec, options_for(dir / "parts"));
  EXPECT_EQ(resumed.finished, 4);
  for (const auto& run : plan_runs(spec, "quick")) {
    for (const char* file : {"episodes.csv", "updates.csv"})
      EXPECT_EQ(read(dir / "whole" / run.dir / file), read(dir / "parts" / run.dir / file))
          << run.dir << "/" << file;
  }
  const SweepResult again = run_sweep(spec, options_for(dir / "parts"));
  EXPECT_EQ(again.skipped, 4);
  EXPECT_EQ(again.finished, 0);
}

// SIGINT to the sweep (as `kill -INT`; a terminal's Ctrl-C also reaches the trainings):
// it passes the signal on, launches nothing more, returns once the running training has
// checkpointed; the same sweep again finishes every run, skipping none that was stopped.
TEST(Sweep, InterruptStopsLaunchingAndTheNextCallFinishes) {
  const fs::path dir = fixture("interrupt");
  std::string text = kSweep;
  text.replace(text.find("run.total_steps=768"), 19, "run.total_steps=40000");
  std::ofstream(dir / "sweep.toml") << text;
  const SweepSpec spec = load_sweep((dir / "sweep.toml").string());
  SweepOptions o = options_for(dir / "out");
  o.jobs = 1;
  std::thread interrupter([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    kill(getpid(), SIGINT);
  });
  const SweepResult stopped = run_sweep(spec, o);
  interrupter.join();
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_LT(stopped.finished, 4);
  const SweepResult done = run_sweep(spec, o);
  EXPECT_FALSE(done.interrupted);
  EXPECT_EQ(done.finished + done.skipped, 4);
  EXPECT_EQ(done.skipped, stopped.finished);
}

TEST(Sweep, ReportWritesEveryFile) {
  const fs::path dir = fixture("report");
  const SweepSpec spec = load_sweep((dir / "sweep.toml").string());
  ASSERT_EQ(run_sweep(spec, options_for(dir / "out")).finished, 4);
  ReportOptions o;
  o.python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  o.plot_script = std::string(GAMMARL_SCRIPTS_DIR) + "/plot_report.py";
  const auto summaries = write_report((dir / "out").string(), o);
  ASSERT_EQ(summaries.size(), 1u);
  EXPECT_NE(summaries[0].verdict.find("tiny: adaptive"), std::string::npos) << summaries[0].verdict;
  for (const char* f : {"curves.csv", "gamma.csv", "table.csv", "table.md", "curve.png",
                        "curve.svg", "gamma.png", "gamma.svg"})
    EXPECT_GT(fs::file_size(dir / "out" / "report" / "tiny" / f), 0u) << f;
  const std::string report = read(dir / "out" / "report" / "report.md");
  EXPECT_NE(report.find("| adaptive | 2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| fixed-0.9 | 2 |"), std::string::npos) << report;
  const std::string table = read(dir / "out" / "report" / "tiny" / "table.csv");
  EXPECT_NE(table.find("fixed-0.9,2,2,"), std::string::npos) << table;
  EXPECT_THROW(write_report((dir / "nothing").string(), o), UsageError);
}

}  // namespace
}  // namespace gammarl::experiments
