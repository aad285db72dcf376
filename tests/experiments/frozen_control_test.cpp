// Frozen-control runs end to end (real tiny `gammarl train` processes on CartPole): each trains
// a fixed gamma equal to where its seed's adaptive run ended, waits for that run, is never
// started at another gamma, resumes like any run, and works across shards of one folder; the
// report's paired statistics on such a sweep; `gammarl sweep --seeds`.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "gammarl/core/error.hpp"
#include "gammarl/core/toml_parse.hpp"
#include "gammarl/experiments/report.hpp"
#include "gammarl/experiments/sweep.hpp"

#ifndef GAMMARL_BINARY
#error "GAMMARL_BINARY must name the gammarl program"
#endif

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

// 6 PPO updates of 4 CartPole envs x 32 steps, checkpoints every 2 (as sweep_test.cpp).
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

// Adaptive starts at an unusual gamma_lo with every digit of a double, so a frozen-control
// run at its gamma differs from any default (0.5, 0.99) and shows the value is carried exactly.
std::string sweep_text(const std::string& strategies, const std::string& seeds) {
  return fmt::format(R"([sweep]
name = "tiny"
config = "tiny.toml"
strategies = [{}]
seeds = [{}]
metric = "return"
set = ["run.env_threads=1", "discount.gamma_lo=0.6180339887498949"]
[scale.quick]
set = ["run.total_steps=768"]
)",
                     strategies, seeds);
}

fs::path fixture(const std::string& name, const std::string& strategies, const std::string& seeds) {
  const fs::path dir = fs::temp_directory_path() / ("gammarl_frozen_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << kTinyConfig;
  std::ofstream(dir / "sweep.toml") << sweep_text(strategies, seeds);
  return dir;
}

SweepOptions options_for(const fs::path& out, int jobs = 2) {
  SweepOptions o;
  o.executable = GAMMARL_BINARY;
  o.out_dir = out.string();
  o.jobs = jobs;
  o.progress = false;
  return o;
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

toml::table toml_of(const fs::path& path) { return parse_toml_file(path.string(), path.string()); }

// The frozen-control run of `seed` trained at exactly the gamma its adaptive run ended at.
void expect_trained_at_adaptive_gamma(const fs::path& out, uint64_t seed) {
  const fs::path adaptive = out / fmt::format("adaptive/seed{}", seed);
  const fs::path control = out / fmt::format("frozen-control/seed{}", seed);
  const toml::table summary = toml_of(adaptive / "summary.toml");
  const double gamma = summary["gamma"].value_or(-1.0);
  ASSERT_GT(gamma, 0);
  // Not vacuous: neither adaptive's default start (0.5) nor the default fixed gamma (0.99).
  EXPECT_NE(gamma, 0.5);
  EXPECT_NE(gamma, 0.99);
  const toml::table config = toml_of(control / "config.toml");
  EXPECT_EQ(config["discount"]["kind"].value_or(std::string()), "fixed") << control;
  EXPECT_EQ(config["discount"]["gamma"].value_or(-1.0), gamma) << control;
  const toml::table from = toml_of(control / "frozen_from.toml");
  EXPECT_EQ(from["gamma"].value_or(-1.0), gamma);
  EXPECT_EQ(from["frozen"].value_or(true), summary["frozen"].value_or(false));
  EXPECT_EQ(from["source"].value_or(std::string()), (adaptive / "summary.toml").string());
  // And the training itself ran at it to the end.
  const toml::table own = toml_of(control / "summary.toml");
  EXPECT_EQ(own["schedule"].value_or(std::string()), "fixed");
  EXPECT_EQ(own["gamma"].value_or(-1.0), gamma);
}

std::map<std::string, std::map<std::string, std::string>> table_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::string cell;
  for (std::stringstream s(line); std::getline(s, cell, ',');) header.push_back(cell);
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    EXPECT_EQ(cells.size(), header.size()) << line;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i)
      rows[cells[0]][header[i]] = cells[i];
  }
  return rows;
}

// Two seeds, two jobs; then the report of the sweep writes the paired columns.
TEST(SweepFrozenControl, TrainsAtTheAdaptiveRunsGammaAndIsReported) {
  const fs::path dir = fixture("e2e", R"("fixed-0.9", "adaptive", "frozen-control")", "1, 2");
  const SweepSpec spec = load_sweep((dir / "sweep.toml").string());
  const SweepResult r = run_sweep(spec, options_for(dir / "out"));
  EXPECT_EQ(r.finished, 6);
  EXPECT_EQ(r.failed, 0);
  for (uint64_t seed : {1, 2}) expect_trained_at_adaptive_gamma(dir / "out", seed);

  ReportOptions o;
  o.figures = false;
  const auto summaries = write_report((dir / "out").string(), o);
  ASSERT_EQ(summaries.size(), 1u);
  EXPECT_NE(summaries[0].paired_verdict.find("paired against fixed-0.9"), std::string::npos)
      << summaries[0].paired_verdict;
  EXPECT_NE(summaries[0].paired_verdict.find("frozen-control "), std::string::npos);
  auto rows = table_rows(dir / "out" / "report" / "tiny" / "table.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows["fixed-0.9"]["tost"], "reference");
  const double fixed_mean = std::stod(rows["fixed-0.9"]["final_mean"]);
  for (const char* name : {"adaptive", "frozen-control"}) {
    auto& row = rows[name];
    EXPECT_EQ(row["paired_reference"], "fixed-0.9");
    EXPECT_EQ(row["paired_n"], "2");
    // Same seeds on both sides: the mean difference is the difference of the means.
    EXPECT_NEAR(std::stod(row["diff_mean"]), std::stod(row["final_mean"]) - fixed_mean, 1e-5);
    EXPECT_NEAR(std::stod(row["margin"]), 0.1 * std::abs(fixed_mean), 1e-5);
    EXPECT_LE(std::stod(row["diff_ci95_lo"]), std::stod(row["diff_ci90_lo"]));
    EXPECT_TRUE(row["tost"] == "equivalent" || row["tost"] == "not shown equivalent")
        << row["tost"];
  }
  const std::string md = read(dir / "out" / "report" / "tiny" / "table.md");
  EXPECT_NE(md.find("minus fixed-0.9 (paired)"), std::string::npos) << md;
  EXPECT_NE(md.find("(reference)"), std::string::npos) << md;
  const std::string report = read(dir / "out" / "report" / "report.md");
  for (const char* part :
       {"**Verdict.** tiny: adaptive", "**Paired verdict.** tiny: paired", "**Paired statistics.**",
        "Adaptive minus frozen-control", "| frozen-control | 2 |"})
    EXPECT_NE(report.find(part), std::string::npos) << part << " not in:\n" << report;

  // Another margin changes the margin column; a bad one is refused by name.
  o.margin_fraction = 0.5;
  write_report((dir / "out").string(), o);
  rows = table_rows(dir / "out" / "report" / "tiny" / "table.csv");
  EXPECT_NEAR(std::stod(rows["adaptive"]["margin"]), 0.5 * std::abs(fixed_mean), 1e-5);
  o.margin_fraction = 0;
  try {
    write_report((dir / "out").string(), o);
    ADD_FAILURE() << "margin fraction 0 accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--margin-fraction 0 is invalid"), std::string::npos)
        << e.what();
  }
}

// Stopped, resumed and finished over three calls, as other runs are: the same metrics, byte
// for byte, as a sweep that was never interrupted.
TEST(SweepFrozenControl, ResumesLikeAnyRun) {
  const fs::path dir = fixture("resume", R"("adaptive", "frozen-control")", "1");
  const SweepSpec spec = load_sweep((dir / "sweep.toml").string());
  // Two jobs, two runs: the second slot is free from the start, so frozen-control waits for
  // adaptive to finish (and must not start at a gamma of its own meanwhile).
  ASSERT_EQ(run_sweep(spec, options_for(dir / "whole", 2)).finished, 2);
  expect_trained_at_adaptive_gamma(dir / "whole", 1);

  SweepOptions parts = options_for(dir / "parts");
  parts.stop_after_updates = 4;
  // Adaptive stops at update 4 of 6: frozen-control has no gamma yet and is not started.
  const SweepResult first = run_sweep(spec, parts);
  EXPECT_EQ(first.stopped, 2);
  EXPECT_EQ(first.failed, 0);
  EXPECT_FALSE(fs::exists(dir / "parts" / "frozen-control" / "seed1" / "config.toml"));
  // Adaptive finishes (updates 5-6); frozen-control starts at its gamma and stops at update 4.
  const SweepResult second = run_sweep(spec, parts);
  EXPECT_EQ(second.finished, 1);
  EXPECT_EQ(second.stopped, 1);
  EXPECT_TRUE(fs::exists(dir / "parts" / "frozen-control" / "seed1" / "checkpoints" / "latest"));
  parts.stop_after_updates = -1;
  const SweepResult third = run_sweep(spec, parts);
  EXPECT_EQ(third.skipped, 1);
  EXPECT_EQ(third.finished, 1);
  expect_trained_at_adaptive_gamma(dir / "parts", 1);
  for (const char* file : {"episodes.csv", "updates.csv"})
    EXPECT_EQ(read(dir / "whole" / "frozen-control" / "seed1" / file),
              read(dir / "parts" / "frozen-control" / "seed1" / file))
        << file;
}

// A failed adaptive run leaves its frozen-control run unstarted (and failed), never trained at
// some other gamma. The "trainer" here fails every adaptive run and runs the rest for real.
// A "trainer" that exits with `code` for every adaptive run and runs the rest for real.
std::string adaptive_exits_with(const fs::path& dir, int code) {
  const fs::path trainer = dir / fmt::format("adaptive_exits_{}.sh", code);
  std::ofstream(trainer) << "#!/bin/sh\nfor a in \"$@\"; do\n  [ \"$a\" = discount.kind=adaptive ] "
                         << "&& { echo adaptive exits here; exit " << code << "; }\ndone\nexec "
                         << GAMMARL_BINARY << " \"$@\"\n";
  fs::permissions(trainer, fs::perms::owner_all);
  return trainer.string();
}

TEST(SweepFrozenControl, FailedAdaptiveRunIsNotReplacedByAnotherGamma) {
  const fs::path dir = fixture("failed", R"("adaptive", "frozen-control")", "1");
  SweepOptions o = options_for(dir / "out");
  o.executable = adaptive_exits_with(dir, 1);
  const SweepResult r = run_sweep(load_sweep((dir / "sweep.toml").string()), o);
  EXPECT_EQ(r.failed, 2);
  EXPECT_EQ(r.finished, 0);
  EXPECT_FALSE(fs::exists(dir / "out" / "frozen-control" / "seed1" / "config.toml"));
  EXPECT_NE(read(dir / "out" / "sweep_timing.csv").find("frozen-control/seed1,not-started"),
            std::string::npos);
}

// Shard 1/2 holds frozen-control but not its adaptive run: it fails clearly, the fixed run
// finishes; once shard 2/2 has run adaptive into the same folder, shard 1/2 again runs it.
TEST(SweepFrozenControl, ShardWithoutItsAdaptiveRunFailsUntilItIsThere) {
  const fs::path dir = fixture("shards", R"("fixed-0.9", "adaptive", "frozen-control")", "1");
  const SweepSpec spec = load_sweep((dir / "sweep.toml").string());
  SweepOptions first = options_for(dir / "out"), second = options_for(dir / "out");
  first.shard_count = second.shard_count = 2;
  second.shard_index = 1;  // plan: fixed, adaptive, frozen-control -> shard 1: fixed, control
  const SweepResult alone = run_sweep(spec, first);
  EXPECT_EQ(alone.finished, 1);
  EXPECT_EQ(alone.failed, 1);
  EXPECT_FALSE(fs::exists(dir / "out" / "frozen-control" / "seed1" / "config.toml"));
  EXPECT_EQ(run_sweep(spec, second).finished, 1);
  const SweepResult again = run_sweep(spec, first);
  EXPECT_EQ(again.skipped, 1);
  EXPECT_EQ(again.finished, 1);
  EXPECT_EQ(again.failed, 0);
  expect_trained_at_adaptive_gamma(dir / "out", 1);
}

// Output and exit code of a shell command.
std::pair<std::string, int> shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  return {output, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

// `gammarl sweep --seeds`: replaces the file's seeds; the folder's record keeps every seed
// run in it; bad lists are refused before anything runs.
TEST(SweepSeedsOption, ReplacesTheFilesSeeds) {
  const fs::path dir = fixture("seeds", R"("fixed-0.9")", "1, 2");
  const std::string sweep =
      fmt::format("{} sweep {} --out {} --jobs 1 --stop-after-updates 0", GAMMARL_BINARY,
                  (dir / "sweep.toml").string(), (dir / "out").string());
  const auto [bad, bad_code] = shell(sweep + " --seeds 5-3");
  EXPECT_EQ(bad_code, 2) << bad;
  EXPECT_NE(bad.find("--seeds '5-3' is invalid"), std::string::npos) << bad;
  EXPECT_FALSE(fs::exists(dir / "out"));

  const auto [out, code] = shell(sweep + " --seeds 7,9");
  EXPECT_EQ(code, 130) << out;  // stopped after 0 updates: resumable
  EXPECT_NE(out.find("1 strategies x 2 seeds"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "out" / "fixed-0.9" / "seed7" / "config.toml"));
  EXPECT_TRUE(fs::exists(dir / "out" / "fixed-0.9" / "seed9" / "config.toml"));
  EXPECT_FALSE(fs::exists(dir / "out" / "fixed-0.9" / "seed1"));
  EXPECT_EQ(toml_of(dir / "out" / "fixed-0.9" / "seed7" / "config.toml")["run"]["seed"].value_or(0),
            7);
  shell(sweep + " --seeds 8");
  const toml::table record = toml_of(dir / "out" / "sweep.toml");
  std::vector<int64_t> seeds;
  for (const auto& s : *record["sweep"]["seeds"].as_array()) seeds.push_back(s.value_or(-1));
  EXPECT_EQ(seeds, (std::vector<int64_t>{7, 8, 9}));
}

}  // namespace
}  // namespace gammarl::experiments

namespace gammarl::experiments {
namespace {

// A training that exits 3 (diverged: a non-finite loss or return) is counted as diverged,
// not failed, and its frozen-control run is not started either.
TEST(SweepFrozenControl, DivergedRunIsReportedAsDiverged) {
  const fs::path dir = fixture("diverged", R"("adaptive", "frozen-control")", "1");
  SweepOptions o = options_for(dir / "out");
  o.executable = adaptive_exits_with(dir, 3);
  const SweepResult r = run_sweep(load_sweep((dir / "sweep.toml").string()), o);
  EXPECT_EQ(r.diverged, 1);
  EXPECT_EQ(r.failed, 1);  // frozen-control, not started
  EXPECT_NE(read(dir / "out" / "sweep_timing.csv").find("adaptive/seed1,diverged"),
            std::string::npos);
}

}  // namespace
}  // namespace gammarl::experiments
