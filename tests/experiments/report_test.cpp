// The report's paired statistics on hand-made run folders (no training): every number against
// a hand computation, pairing by seed when strategies ran different seeds.
#include "gammarl/experiments/report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A run whose every episode returns `final` (so its final performance is `final`).
void write_run(const fs::path& sweep, const std::string& strategy, int seed, double final) {
  const fs::path dir = sweep / strategy / fmt::format("seed{}", seed);
  fs::create_directories(dir);
  std::ofstream csv(dir / "episodes.csv");
  csv << "episode,return\n";
  for (int i = 0; i < 10; ++i) csv << fmt::format("{},{}\n", i, final);
}

// An empty folder ROOT holding a sweep record ROOT/NAME/sweep.toml (quick scale, metric
// "return") with these strategies and seeds (TOML array items); returns ROOT/NAME.
fs::path make_sweep(const fs::path& root, const std::string& name, const std::string& strategies,
                    const std::string& seeds) {
  fs::remove_all(root);
  const fs::path sweep = root / name;
  fs::create_directories(sweep);
  std::ofstream(sweep / "sweep.toml") << fmt::format(
      "[sweep]\nname = \"{}\"\nscale = \"quick\"\nmetric = \"return\"\nstrategies = [{}]\n"
      "seeds = [{}]\n",
      name, strategies, seeds);
  return sweep;
}

// table.csv as strategy -> column -> cell.
std::map<std::string, std::map<std::string, std::string>> table(const fs::path& path) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream s(line); std::getline(s, cell, ',');) header.push_back(cell);
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream s(line); std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    EXPECT_EQ(cells.size(), header.size()) << line;
    for (size_t i = 0; i < std::min(cells.size(), header.size()); ++i)
      rows[cells[0]][header[i]] = cells[i];
  }
  return rows;
}

double cell(std::map<std::string, std::string>& row, const std::string& column) {
  EXPECT_FALSE(row[column].empty()) << column;
  return row[column].empty() ? 0.0 : std::stod(row[column]);
}

// fixed-0.9 (the best fixed, mean 11) on seeds 1-5; fixed-0.5 far below; adaptive on seeds
// 1-4 only, close to fixed-0.9; frozen-control about 1 below fixed-0.9 on every seed.
TEST(ReportPaired, HandMadeRunsGiveHandComputedColumns) {
  const fs::path root = fs::temp_directory_path() / "gammarl_report_paired";
  const fs::path sweep =
      make_sweep(root, "tiny", "\"fixed-0.5\", \"fixed-0.9\", \"adaptive\", \"frozen-control\"",
                 "1, 2, 3, 4, 5");
  const std::vector<double> best{10, 12, 11, 13, 9}, low{5, 6, 5, 6, 5},
      adaptive{10.2, 11.9, 11.1, 13.0}, control{9, 10.8, 10.2, 11.9, 8.1};
  for (int seed = 1; seed <= 5; ++seed) {
    write_run(sweep, "fixed-0.9", seed, best[seed - 1]);
    write_run(sweep, "fixed-0.5", seed, low[seed - 1]);
    write_run(sweep, "frozen-control", seed, control[seed - 1]);
    if (seed <= 4) write_run(sweep, "adaptive", seed, adaptive[seed - 1]);
  }
  ReportOptions options;
  options.figures = false;
  const auto summaries = write_report(root.string(), options);
  ASSERT_EQ(summaries.size(), 1u);
  auto rows = table(root / "report" / "tiny" / "table.csv");

  EXPECT_EQ(rows["fixed-0.9"]["tost"], "reference");
  for (auto& [name, row] : rows) {
    EXPECT_EQ(row["paired_reference"], "fixed-0.9") << name;
    EXPECT_NEAR(cell(row, "margin"), 1.1, 1e-9) << name;  // 10% of |11|
  }
  // adaptive - fixed-0.9 over seeds 1-4 (seed 5 has no adaptive run): {0.2, -0.1, 0.1, 0},
  // mean 0.05, sd 0.129099, se 0.064550; 95%: -+ 3.182 se = [-0.155397, 0.255397];
  // 90%: -+ 2.353 se = [-0.101885, 0.201885], inside -+1.1: equivalent.
  auto& a = rows["adaptive"];
  EXPECT_EQ(a["paired_n"], "4");
  EXPECT_NEAR(cell(a, "diff_mean"), 0.05, 1e-6);
  EXPECT_NEAR(cell(a, "diff_ci95_lo"), -0.155397, 2e-6);
  EXPECT_NEAR(cell(a, "diff_ci95_hi"), 0.255397, 2e-6);
  EXPECT_NEAR(cell(a, "diff_ci90_lo"), -0.101885, 2e-6);
  EXPECT_NEAR(cell(a, "diff_ci90_hi"), 0.201885, 2e-6);
  EXPECT_EQ(a["tost"], "equivalent");
  EXPECT_EQ(a["direction"], "");
  // frozen-control - fixed-0.9: {-1, -1.2, -0.8, -1.1, -0.9}, mean -1; 95% [-1.196293,
  // -0.803707]: worse; 90% [-1.150755, -0.849245] reaches past -1.1: not shown equivalent.
  auto& f = rows["frozen-control"];
  EXPECT_EQ(f["paired_n"], "5");
  EXPECT_NEAR(cell(f, "diff_mean"), -1.0, 1e-6);
  EXPECT_NEAR(cell(f, "diff_ci95_lo"), -1.196293, 2e-6);
  EXPECT_NEAR(cell(f, "diff_ci90_lo"), -1.150755, 2e-6);
  EXPECT_EQ(f["tost"], "not shown equivalent");
  EXPECT_EQ(f["direction"], "worse");
  // fixed-0.5 - fixed-0.9: {-5, -6, -6, -7, -4}, mean -5.6, sd 1.140175; 95% -+ 1.415488.
  auto& l = rows["fixed-0.5"];
  EXPECT_NEAR(cell(l, "diff_mean"), -5.6, 1e-6);
  EXPECT_NEAR(cell(l, "diff_ci95_hi"), -4.184512, 2e-6);
  EXPECT_EQ(l["direction"], "worse");

  EXPECT_EQ(summaries[0].paired_verdict,
            "tiny: paired against fixed-0.9 (TOST and one-sided t-tests at alpha = 0.05, margin "
            "±1.100): adaptive equivalent (0.050, 90% [-0.102, 0.202], 4 seeds); frozen-control "
            "not shown equivalent, worse (-1.000, 90% [-1.151, -0.849], 5 seeds)");
  const std::string report = read(root / "report" / "report.md");
  EXPECT_NE(report.find("- " + summaries[0].verdict), std::string::npos);  // kept
  EXPECT_NE(report.find("**Paired verdict.** " + summaries[0].paired_verdict), std::string::npos);
  // adaptive - frozen-control over seeds 1-4: {1.2, 1.1, 0.9, 1.1}, mean 1.075, se 0.062915;
  // 95% [0.875, 1.275]: better; 90% [0.927, 1.223] passes +1.1: not shown equivalent.
  EXPECT_NE(report.find("Adaptive minus frozen-control (does adapting help, beyond the gamma it "
                        "ended at?): 1.075 [0.875, 1.275] (90% [0.927, 1.223]) over 4 seeds: not "
                        "shown equivalent, better."),
            std::string::npos)
      << report;
  const std::string md = read(root / "report" / "tiny" / "table.md");
  EXPECT_NE(md.find("| 0.050 [-0.155, 0.255] (4 seeds) | equivalent |"), std::string::npos) << md;
  EXPECT_NE(md.find("(TOST; better / worse: one-sided), margin ±1.100"), std::string::npos) << md;

  // A 20% margin (2.2) makes frozen-control equivalent (still worse: 0 is outside its 95%).
  options.margin_fraction = 0.2;
  write_report(root.string(), options);
  rows = table(root / "report" / "tiny" / "table.csv");
  EXPECT_NEAR(cell(rows["frozen-control"], "margin"), 2.2, 1e-9);
  EXPECT_EQ(rows["frozen-control"]["tost"], "equivalent");
  EXPECT_EQ(rows["frozen-control"]["direction"], "worse");
}

// The training time comes from each run's timing.csv, whose wall_s restarts in every process
// of a resumed run (so a run trained on another machine, or restored, counts too); a run
// without timing.csv is left out of the count.
TEST(ReportTiming, TrainingTimeAddsEveryProcessOfEveryRun) {
  const fs::path root = fs::temp_directory_path() / "gammarl_report_timing";
  const fs::path sweep = make_sweep(root, "timed", "\"fixed-0.5\", \"fixed-0.9\"", "1, 2");
  for (int seed = 1; seed <= 2; ++seed) {
    write_run(sweep, "fixed-0.5", seed, 1.0);
    write_run(sweep, "fixed-0.9", seed, 2.0);
  }
  // fixed-0.5/seed1: one process, 90 s. fixed-0.9/seed1: stopped at 60 s, resumed for 30 s.
  std::ofstream(sweep / "fixed-0.5" / "seed1" / "timing.csv")
      << "update,env_steps,wall_s,steps_per_s\n1,10,45.0,1\n2,20,90.0,1\n";
  std::ofstream(sweep / "fixed-0.9" / "seed1" / "timing.csv")
      << "update,env_steps,wall_s,steps_per_s\n1,10,30.0,1\n2,20,60.0,1\n2,20,15.0,1\n3,30,30.0,"
         "1\n";
  ReportOptions options;
  options.figures = false;
  write_report(root.string(), options);
  const std::string report = read(root / "report" / "report.md");
  EXPECT_NE(report.find("Training time (the sum of 2 runs' wall times, each run's timing.csv): "
                        "3.0 min."),
            std::string::npos)
      << report;
}

// Issue 34: the headline is the paired test. fixed-0.9 {10, 14, 8, 16, 12}: mean 12, 95%
// [8.074, 15.926]; adaptive 2 below it in every seed, give or take 0.2: mean 10, inside that
// interval, so the unpaired rule said REACHED. Paired: -2.000, sd 0.158114, se 0.070711,
// 90% -+ 2.132 se = [-2.151, -1.849], below -1.200 (10% of 12): did NOT reach.
TEST(ReportHeadline, IsThePairedNonInferiorityTest) {
  const fs::path root = fs::temp_directory_path() / "gammarl_report_headline";
  const fs::path sweep =
      make_sweep(root, "head", "\"fixed-0.5\", \"fixed-0.9\", \"adaptive\"", "1, 2, 3, 4, 5");
  const std::vector<double> best{10, 14, 8, 16, 12}, gap{2.1, 1.9, 2.0, 2.2, 1.8};
  for (int seed = 1; seed <= 5; ++seed) {
    write_run(sweep, "fixed-0.9", seed, best[seed - 1]);
    write_run(sweep, "fixed-0.5", seed, 1.0);
    write_run(sweep, "adaptive", seed, best[seed - 1] - gap[seed - 1]);
  }
  ReportOptions options;
  options.figures = false;
  const auto summaries = write_report(root.string(), options);
  EXPECT_EQ(summaries[0].verdict.rfind(
                "head: adaptive did NOT reach the best fixed gamma (fixed-0.9): paired over 5 "
                "seeds, adaptive - fixed-0.9 = -2.000, 90% [-2.151, -1.849] against -1.200 "
                "(non-inferiority, one-sided paired t-test at alpha = 0.05)",
                0),
            0u)
      << summaries[0].verdict;
  const std::string report = read(root / "report" / "report.md");
  EXPECT_EQ(report.find("REACHED"), std::string::npos) << report;
  // A wider margin (20%: 2.4): non-inferior, so REACHED.
  options.margin_fraction = 0.2;
  EXPECT_NE(write_report(root.string(), options)[0].verdict.find("adaptive REACHED the best"),
            std::string::npos);
}

// Two tasks, seeds 1-2. ta: fixed-0.5 {0, 0}, fixed-0.9 {10, 10}, adaptive {5, 10}; tb:
// fixed-0.5 {2, 2}, fixed-0.9 {4, 4}, adaptive {4, 3}. Normalised: adaptive {0.5, 1} and
// {1, 0.5}: IQM of the 4 pooled (1 dropped at each end) 0.75; against fixed-0.9 (1 in every
// run) P(improvement) = (0.25 + 0.25) / 2; the profile above 0.5: 2 of 4 runs.
TEST(ReportAcrossTasks, NormalisedIqmImprovementAndProfileByHand) {
  const fs::path root = fs::temp_directory_path() / "gammarl_report_tasks";
  fs::remove_all(root);
  const std::string strategies = "\"fixed-0.5\", \"fixed-0.9\", \"adaptive\"";
  const std::map<std::string, std::map<std::string, std::vector<double>>> finals{
      {"ta", {{"fixed-0.5", {0, 0}}, {"fixed-0.9", {10, 10}}, {"adaptive", {5, 10}}}},
      {"tb", {{"fixed-0.5", {2, 2}}, {"fixed-0.9", {4, 4}}, {"adaptive", {4, 3}}}}};
  for (const auto& [task, by_strategy] : finals) {
    const fs::path parent = root / ("sweeps_" + task);
    const fs::path sweep = make_sweep(parent, task, strategies, "1, 2");
    for (const auto& [strategy, values] : by_strategy)
      for (int seed = 1; seed <= 2; ++seed) write_run(sweep, strategy, seed, values[seed - 1]);
    fs::rename(sweep, root / task);
    fs::remove_all(parent);
  }
  ReportOptions options;
  options.figures = false;
  options.out_dir = (root / "out").string();
  write_report(root.string(), options);
  auto rows = table(root / "out" / "aggregate.csv");
  EXPECT_EQ(rows["adaptive"]["tasks"], "2");
  EXPECT_EQ(rows["adaptive"]["runs"], "4");
  EXPECT_NEAR(cell(rows["adaptive"], "iqm"), 0.75, 1e-9);
  EXPECT_NEAR(cell(rows["adaptive"], "p_improvement"), 0.25, 1e-9);
  EXPECT_LE(cell(rows["adaptive"], "iqm_lo"), 0.75);
  EXPECT_GE(cell(rows["adaptive"], "iqm_hi"), 0.75);
  EXPECT_EQ(rows["adaptive"]["resamples"], "2000");
  EXPECT_NEAR(cell(rows["fixed-0.9"], "iqm"), 1.0, 1e-9);
  EXPECT_NEAR(cell(rows["fixed-0.9"], "iqm_lo"), 1.0, 1e-9);  // every run scores 1
  EXPECT_NEAR(cell(rows["fixed-0.9"], "p_improvement"), 0.5, 1e-9);
  EXPECT_NEAR(cell(rows["fixed-0.5"], "iqm"), 0.0, 1e-9);
  const std::string profile = read(root / "out" / "profile.csv");
  EXPECT_NE(profile.find("\nadaptive,0.50,0.500000,"), std::string::npos) << profile;
  EXPECT_NE(profile.find("\nadaptive,-1.00,1.000000,1.000000,1.000000\n"), std::string::npos);
  const std::string report = read(root / "out" / "report.md");
  EXPECT_NE(report.find("## Across tasks (2 experiments)"), std::string::npos) << report;
  EXPECT_NE(report.find("| adaptive | 4 | 0.750 ["), std::string::npos) << report;
}

}  // namespace
}  // namespace gammarl::experiments
