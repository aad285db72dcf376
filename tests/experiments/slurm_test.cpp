// The Slurm job arrays a sweep becomes, the status read from a sweep folder, and one run of
// a plan by index. (The real cluster: tests/cli/slurm_sweep.sh.)
#include "gammarl/experiments/slurm.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gammarl/core/error.hpp"
#include "gammarl/experiments/sweep.hpp"
#include "gammarl/experiments/sweep_status.hpp"

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

SweepSpec spec_with_frozen_control() {
  return parse_sweep(R"([sweep]
name = "s"
config = "tiny.toml"
strategies = ["fixed-0.9", "adaptive", "frozen-control"]
seeds = [1, 2]
metric = "return"
[scale.quick]
set = ["run.total_steps=100"]
)",
                     "/tmp/s.toml");
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gammarl_slurm_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void touch(const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "x\n";
}

SlurmSweep sweep_in(const fs::path& out) {
  return {"s", "/opt/gammarl", "/data/s.toml", out, "/data", "quick", ""};
}

TEST(Slurm, ArrayRangesAndQuoting) {
  EXPECT_EQ(array_ranges({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
  EXPECT_EQ(array_ranges({3}), "3");
  EXPECT_EQ(shell_quote("a b'c"), "'a b'\\''c'");
}

TEST(Slurm, OneTaskPerUnfinishedRunFrozenControlAfterTheRest) {
  const SweepSpec spec = spec_with_frozen_control();
  const auto plan = plan_runs(spec, "quick");
  ASSERT_EQ(plan.size(), 6u);
  const fs::path out = fresh_dir("arrays");
  touch(out / plan[0].dir / "summary.toml");  // finished: left out
  SlurmOptions options;
  options.time_limit = "4:00:00";
  options.partition = "short";
  options.max_parallel = 3;
  options.cpus_per_run = 2;
  SlurmSweep sweep = sweep_in(out);
  sweep.seeds = "1-2";
  const auto arrays = slurm_arrays(sweep, plan, options);
  ASSERT_EQ(arrays.size(), 2u);
  std::vector<int64_t> runs, frozen;
  for (size_t i = 1; i < plan.size(); ++i)
    (plan[i].gamma_from.empty() ? runs : frozen).push_back(static_cast<int64_t>(i));
  EXPECT_EQ(arrays[0].indices, runs);
  EXPECT_EQ(arrays[1].indices, frozen);
  EXPECT_FALSE(arrays[0].after_previous);
  EXPECT_TRUE(arrays[1].after_previous);
  const std::string& s = arrays[0].script;
  for (const std::string& line :
       {fmt::format("#SBATCH --array={}%3\n", array_ranges(runs)), std::string("#SBATCH --requeue\n"),
        std::string("#SBATCH --signal=B:USR1@120\n"), std::string("#SBATCH --time=4:00:00\n"),
        std::string("#SBATCH --partition=short\n"), std::string("#SBATCH --cpus-per-task=2\n"),
        std::string("trap requeue USR1\n"), std::string("trap stop TERM\n")})
    EXPECT_NE(s.find(line), std::string::npos) << line << "\nin\n" << s;
  EXPECT_NE(s.find("'/opt/gammarl' sweep '/data/s.toml' --scale 'quick' --out '" + out.string() +
                   "' --jobs 1 --run-index \"$SLURM_ARRAY_TASK_ID\" --seeds '1-2' &"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
}

TEST(Slurm, NothingToSubmitWhenEveryRunFinishedAndBadOptionsAreNamed) {
  const SweepSpec spec = spec_with_frozen_control();
  const auto plan = plan_runs(spec, "quick");
  const fs::path out = fresh_dir("finished");
  for (const auto& run : plan) touch(out / run.dir / "summary.toml");
  EXPECT_TRUE(slurm_arrays(sweep_in(out), plan, {}).empty());
  SlurmOptions bad;
  bad.time_limit = "four hours";
  try {
    slurm_arrays(sweep_in(out), plan, bad);
    FAIL() << "a bad --time was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--time 'four hours' is invalid"), std::string::npos);
  }
  bad = {};
  bad.cpus_per_run = 0;
  EXPECT_THROW(slurm_arrays(sweep_in(out), plan, bad), UsageError);
}

TEST(SweepStatus, EveryStateIsReadFromTheFolder) {
  const SweepSpec spec = spec_with_frozen_control();
  const auto plan = plan_runs(spec, "quick");  // fixed x2, adaptive x2, frozen x2
  const fs::path out = fresh_dir("status");
  touch(out / plan[0].dir / "summary.toml");                    // done
  touch(out / plan[1].dir / "checkpoints" / "latest");           // stopped (resumable)
  std::ofstream(out / "sweep_timing.csv") << "run,status,wall_s\n"
                                          << plan[2].dir << ",failed,1.0\n"
                                          << plan[3].dir << ",stopped,1.0\n"
                                          << plan[3].dir << ",diverged,2.0\n";
  // plan[4] is running: something holds its lock, as a training does.
  const fs::path lock = run_lock_path(out, plan[4]);
  fs::create_directories(lock.parent_path());
  const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_TRUE(run_is_running(out, plan[4]));
  EXPECT_FALSE(run_is_running(out, plan[5]));
  const SweepStatus status = sweep_status(spec, plan, out);
  close(fd);
  ASSERT_EQ(status.runs.size(), 6u);
  EXPECT_EQ(status.runs[0].second, RunStatus::done);
  EXPECT_EQ(status.runs[1].second, RunStatus::stopped);
  EXPECT_EQ(status.runs[2].second, RunStatus::failed);
  EXPECT_EQ(status.runs[3].second, RunStatus::diverged);  // the last ending counts
  EXPECT_EQ(status.runs[4].second, RunStatus::running);
  EXPECT_EQ(status.runs[5].second, RunStatus::not_started);
  EXPECT_EQ(status.all.total(), 6);
  EXPECT_EQ(status.by_strategy.at(plan[0].strategy).done, 1);
  EXPECT_FALSE(run_is_running(out, plan[4]));  // released with the descriptor

  const nlohmann::json j = nlohmann::json::parse(status_json(status));
  EXPECT_EQ(j["totals"]["done"], 1);
  EXPECT_EQ(j["totals"]["not_started"], 1);
  EXPECT_EQ(j["runs"][5]["status"], "not_started");
  EXPECT_EQ(j["runs"][4]["run"], plan[4].dir);
  const std::string table = format_status(status, {"fixed-0.9", "adaptive", "frozen-control"});
  EXPECT_NE(table.find("all"), std::string::npos) << table;
}

TEST(SweepRunIndex, AnIndexOutsideThePlanIsRefusedByName) {
  const SweepSpec spec = spec_with_frozen_control();
  SweepOptions options;
  options.out_dir = fresh_dir("index").string();
  options.run_index = 6;
  try {
    run_sweep(spec, options);
    FAIL() << "an index past the plan was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--run-index 6 is invalid: the plan has 6 runs (0 to 5)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gammarl::experiments
