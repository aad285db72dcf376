#include "gammarl/experiments/compare_runs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gammarl/core/error.hpp"

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

// A run folder by hand: its config, `returns` as its episodes, gammas over its updates.
void write_run(const fs::path& dir, const std::string& kind, const std::vector<double>& returns,
               const std::vector<double>& gammas) {
  fs::create_directories(dir);
  std::ofstream(dir / "config.toml") << "[run]\nalgo = \"ppo\"\nenv = \"py:Mine\"\n[discount]\nkind = \""
                                     << kind << "\"\ngamma = 0.97\n";
  std::ofstream episodes(dir / "episodes.csv");
  episodes << "episode,env_steps,env,return,length,terminated\n";
  for (size_t i = 0; i < returns.size(); ++i)
    episodes << i << "," << 10 * (i + 1) << ",0," << returns[i] << ",10,1\n";
  std::ofstream updates(dir / "updates.csv");
  updates << "update,env_steps,episodes,gamma\n";
  for (size_t i = 0; i < gammas.size(); ++i) updates << i + 1 << "," << 100 * (i + 1) << ",0," << gammas[i] << "\n";
}

TEST(CompareRuns, RowsByHandAndClashingNamesGetTheirPaths) {
  const fs::path root = fs::temp_directory_path() / "gammarl_compare_runs_test";
  fs::remove_all(root);
  std::vector<double> twenty;
  for (int i = 1; i <= 20; ++i) twenty.push_back(i);
  write_run(root / "a" / "run", "fixed", twenty, {0.97, 0.97});
  write_run(root / "b" / "run", "adaptive", {5, 7, 9}, {0.5, 0.6, 0.65});
  std::ofstream(root / "b" / "run" / "summary.toml") << "finished = true\n";
  CompareOptions options;
  options.out_dir = (root / "out").string();
  options.figures = false;
  const auto rows = compare_runs({(root / "a" / "run").string(), (root / "b" / "run").string()}, options);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].label, (root / "a" / "run").string());  // both are called "run"
  EXPECT_EQ(rows[0].discount, "fixed 0.97");
  EXPECT_EQ(rows[0].env, "py:Mine");
  EXPECT_DOUBLE_EQ(rows[0].first, 1.5);  // episodes 1 and 2 of 20
  EXPECT_DOUBLE_EQ(rows[0].last, 19.5);
  EXPECT_DOUBLE_EQ(rows[0].env_steps, 200);
  EXPECT_FALSE(rows[0].finished);
  EXPECT_DOUBLE_EQ(rows[1].first, 5);  // a tenth of 3 episodes: the first one
  EXPECT_DOUBLE_EQ(rows[1].last, 9);
  EXPECT_DOUBLE_EQ(rows[1].gamma, 0.65);
  EXPECT_TRUE(rows[1].finished);
  EXPECT_TRUE(fs::exists(root / "out" / "runs.csv"));
  std::ifstream md(root / "out" / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("| adaptive | 300 | 3 | 5.000 | 9.000 | 0.6500 | yes |"), std::string::npos) << text;

  options.metric = "lines_cleared";
  EXPECT_THROW(compare_runs({(root / "b" / "run").string()}, options), UsageError);
  EXPECT_THROW(compare_runs({root.string()}, options), UsageError);  // not a run folder
  fs::remove_all(root);
}

}  // namespace
}  // namespace gammarl::experiments
