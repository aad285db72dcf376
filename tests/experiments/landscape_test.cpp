// The gamma benchmark's statistics (landscape.hpp) on hand-made finals.
#include "gammarl/experiments/landscape.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

TEST(Landscape, FixedGammaParsesOnlyFixedStrategies) {
  EXPECT_DOUBLE_EQ(fixed_gamma("fixed-0.93"), 0.93);
  EXPECT_DOUBLE_EQ(fixed_gamma("fixed-0.995"), 0.995);
  EXPECT_TRUE(std::isnan(fixed_gamma("fixed-x")));
  EXPECT_TRUE(std::isnan(fixed_gamma("fixed-0.9a")));
  EXPECT_TRUE(std::isnan(fixed_gamma("adaptive")));
}

TEST(Landscape, SpearmanByHand) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {9, 5, 3, 0}), -1.0);
  // Ties take their mean rank: x ranks 1, 2.5, 2.5, 4 against 1, 2, 3, 4: 4.5 / sqrt(4.5 x 5).
  EXPECT_NEAR(spearman({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(22.5), 1e-12);
  // Ranks, not values: a monotone but curved relation is still 1.
  EXPECT_DOUBLE_EQ(spearman({0.5, 0.85, 0.99}, {1, 100, 10000}), 1.0);
  EXPECT_TRUE(std::isnan(spearman({0.99, 0.99, 0.99}, {0.5, 0.85, 0.99})));  // constant
  // Constant up to rounding (0.1 + 0.2 != 0.3 in the last bit) is constant too.
  EXPECT_TRUE(std::isnan(spearman({0.1 + 0.2, 0.3, 0.3}, {0.5, 0.85, 0.99})));
  EXPECT_TRUE(std::isnan(spearman({1, 2}, {1, 2})));                         // too few
}

TEST(Landscape, FarEndIsFarthestInLogHorizon) {
  const std::vector<double> grid{0.5, 0.75, 0.85, 0.93, 0.97, 0.99, 0.995};
  EXPECT_EQ(far_end(grid, 0.85), 0.995);  // |log 200 - log 6.67| = 3.40 > |log 2 - log 6.67| = 1.20
  EXPECT_EQ(far_end(grid, 0.97), 0.5);    // 2.81 > 1.81
  EXPECT_EQ(far_end(grid, 0.93), 0.995);  // 2.64 > 1.97: 0.93 is nearer 0.5 in horizon
  EXPECT_EQ(far_end(grid, 0.5), 0.995);
  EXPECT_EQ(far_end(grid, 0.995), 0.5);
}

// A task whose fixed gamma g_k has finals base_k + seed noise, and two methods.
TaskFinals task(const std::string& name, const std::vector<double>& grid,
                const std::vector<double>& means, double tracker_gamma) {
  TaskFinals t;
  t.name = name;
  t.metric = "return";
  t.run_seconds = 10;
  const double noise[] = {-0.5, 0.5, -0.25, 0.25, 0.0};
  for (size_t k = 0; k < grid.size(); ++k) {
    const std::string s = fmt::format("fixed-{}", grid[k]);
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const double f = means[k] + noise[seed - 1];
      t.final_by_seed[s][seed] = f;
      t.gamma_by_seed[s][seed] = grid[k];
    }
  }
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    t.final_by_seed["tracker"][seed] = 5.0;
    t.gamma_by_seed["tracker"][seed] = tracker_gamma + 0.001 * static_cast<double>(seed);
    t.final_by_seed["contrarian"][seed] = 5.0;
    t.gamma_by_seed["contrarian"][seed] = 1.0 - tracker_gamma;
  }
  return t;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Landscape, BestGammasSeparationAndRankCorrelationByHand) {
  const std::vector<double> grid{0.5, 0.85, 0.99, 0.995};
  // low: best 0.5, 9 above its far end 0.995. mid: best 0.85, far end 0.995 (1.1 above).
  // high: best 0.99, far end 0.5 (9.9 above; 0.995's 9.8 is near, not far). flat: every gamma
  // alike, so the best is the first, 0.5, and not shown above its far end.
  const std::vector<TaskFinals> tasks{
      task("low", grid, {10, 6, 2, 1}, 0.5), task("mid", grid, {3, 8, 7, 6.9}, 0.85),
      task("high", grid, {0, 5, 9.9, 9.8}, 0.99),
      task("flat", grid, {4, 4, 4, 4}, 0.995)};  // all equal: best is the first, 0.5
  const fs::path out = fs::temp_directory_path() / "gammarl_landscape_test";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string md = landscape(tasks, out);
  const std::string variants = read_text(out / "variants.csv");
  EXPECT_NE(variants.find("low,return,0.5,10.000000,0.995,1.000000,0.995,1.000000,5,9.000000"),
            std::string::npos)
      << variants;
  EXPECT_NE(variants.find("high,return,0.99,9.900000,0.5,0.000000,0.5,0.000000,5,9.900000"),
            std::string::npos)
      << variants;
  // flat: best = far end is impossible (0.5 vs 0.995, difference 0): not separated.
  EXPECT_NE(variants.find("flat,return,0.5,4.000000,0.5,4.000000,0.995,4.000000,5,0.000000"),
            std::string::npos)
      << variants;
  EXPECT_NE(variants.find(",0,low,10.0\n"), std::string::npos) << variants;  // flat's row
  // low: 2 (low, flat); 1 separated (low). high: 1 (high), separated. middle: mid.
  EXPECT_NE(md.find("<= 0.9 in 3 variants (2 of them shown above"), std::string::npos) << md;
  EXPECT_NE(md.find(">= 0.97 in 1 (1 shown), in between in 0"), std::string::npos) << md;
  // tracker ends at 0.503, 0.853, 0.993, 0.998 (means over seeds) against the bests 0.5, 0.85,
  // 0.99, 0.5; the interval's estimate is the statistic on the data.
  const double rho = spearman({0.503, 0.853, 0.993, 0.998}, {0.5, 0.85, 0.99, 0.5});
  const std::string rank = read_text(out / "rank.csv");
  EXPECT_NE(rank.find(fmt::format("tracker,4,{:.6f},", rho)), std::string::npos) << rank;
  EXPECT_NE(rank.find("fixed-0.85,4,,,,"), std::string::npos) << rank;  // constant: no rho
  const std::string scores = read_text(out / "scores.csv");
  // tracker on "low": final 5, normalised (5 - 1) / (10 - 1), regret 10 - 5.
  EXPECT_NE(scores.find("low,tracker,5,5.000000,0.444444,5.000000,0.555556,0.503000,"),
            std::string::npos)
      << scores;
  const std::string finals = read_text(out / "finals.csv");
  EXPECT_NE(finals.find("\nlow,tracker,1,5.000000,0.501000\n"), std::string::npos) << finals;
  EXPECT_NE(finals.find("\nhigh,fixed-0.99,2,10.400000,0.990000\n"), std::string::npos) << finals;
  fs::remove_all(out);
}

}  // namespace
}  // namespace gammarl::experiments
