// `gammarl report` on damaged sweep folders (found by tests/cli/fuzz_cli.py): a cell that is
// not a number and a sweep record whose names would lead out of the folder are usage errors
// naming the file, never a bare "stod" (exit 1) or a report written outside --out; a folder
// where summary.toml should be does not make a run finished; a finished run that lost its
// episodes is left out with a warning naming it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gammarl/core/error.hpp"
#include "gammarl/experiments/report.hpp"

namespace gammarl::experiments {
namespace {
namespace fs = std::filesystem;

// ROOT/tiny/sweep.toml with these [sweep] lines (name, strategies, seeds), and fixed-0.9 on
// seeds 1 and 2 with 10 episodes each.
fs::path make_sweep(const std::string& test, const std::string& record) {
  const fs::path root = fs::temp_directory_path() / ("gammarl_report_damaged_" + test);
  fs::remove_all(root);
  const fs::path sweep = root / "tiny";
  for (int seed = 1; seed <= 2; ++seed) {
    const fs::path dir = sweep / "fixed-0.9" / fmt::format("seed{}", seed);
    fs::create_directories(dir);
    std::ofstream csv(dir / "episodes.csv");
    csv << "episode,env_steps,return\n";
    for (int i = 0; i < 10; ++i) csv << fmt::format("{},{},{}\n", i, 10 * i, i + seed);
    std::ofstream(dir / "updates.csv") << "update,env_steps,gamma\n1,50,0.9\n2,100,0.9\n";
  }
  std::ofstream(sweep / "sweep.toml") << "[sweep]\nscale = \"quick\"\nmetric = \"return\"\n"
                                      << record << "\n";
  return sweep;
}

const std::string kGoodRecord = "name = \"tiny\"\nstrategies = [\"fixed-0.9\"]\nseeds = [1, 2]";

// The UsageError's message, or what else happened.
std::string usage_error(const fs::path& sweep) {
  ReportOptions options;
  options.figures = false;
  try {
    write_report(sweep.string(), options);
  } catch (const UsageError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return fmt::format("not a UsageError: {}", e.what());
  }
  return "no error";
}

void replace_line(const fs::path& file, int line_index, const std::string& line) {
  std::ifstream in(file);
  std::string text, l;
  for (int i = 0; std::getline(in, l); ++i) text += (i == line_index ? line : l) + "\n";
  in.close();
  std::ofstream(file) << text;
}

TEST(ReportDamaged, ACellThatIsNotANumberIsAUsageErrorNamingFileLineAndColumn) {
  struct Case {
    std::string file;
    int line_index;  // 0: the header
    std::string line, expected;
  };
  const std::vector<Case> cases = {
      {"episodes.csv", 3, "2,20,abc",
       "episodes.csv: line 4, column 'return': 'abc' is not a number"},
      {"episodes.csv", 5, "4,40,1e999",
       "episodes.csv: line 6, column 'return': '1e999' is not a number"},
      {"episodes.csv", 1, "0,0,5x", "episodes.csv: line 2, column 'return': '5x' is not a number"},
      {"updates.csv", 2, "2,100,0.9.9",
       "updates.csv: line 3, column 'gamma': '0.9.9' is not a number"},
      {"updates.csv", 1, "1,#,0.9", "updates.csv: line 2, column 'env_steps': '#' is not a number"},
  };
  for (const Case& c : cases) {
    const fs::path sweep = make_sweep("cell", kGoodRecord);
    replace_line(sweep / "fixed-0.9" / "seed2" / c.file, c.line_index, c.line);
    const std::string error = usage_error(sweep);
    EXPECT_NE(error.find((sweep / "fixed-0.9" / "seed2" / c.expected).string()), std::string::npos)
        << c.file << " " << c.line << ": " << error;
  }
  // Empty cells, nan and inf are numbers to the report (an empty cell reads as NaN).
  const fs::path sweep = make_sweep("cell", kGoodRecord);
  replace_line(sweep / "fixed-0.9" / "seed2" / "episodes.csv", 3, "2,,nan");
  replace_line(sweep / "fixed-0.9" / "seed2" / "episodes.csv", 4, "3,30,-inf");
  EXPECT_EQ(usage_error(sweep), "no error");
}

TEST(ReportDamaged, ASweepRecordWithNamesThatLeaveTheFolderIsRefused) {
  const std::vector<std::pair<std::string, std::string>> records = {
      {"name = \"../escape\"\nstrategies = [\"fixed-0.9\"]\nseeds = [1]", "name"},
      {"name = \"a/b\"\nstrategies = [\"fixed-0.9\"]\nseeds = [1]", "name"},
      {"name = \"..\"\nstrategies = [\"fixed-0.9\"]\nseeds = [1]", "name"},
      {"name = \"a\\nb\"\nstrategies = [\"fixed-0.9\"]\nseeds = [1]", "name"},
      {"name = \"tiny\"\nstrategies = [\"../..\"]\nseeds = [1]", "strategies"},
      {"name = \"tiny\"\nstrategies = [\"fixed-0.9\", \".\"]\nseeds = [1]", "strategies"},
      {"name = \"tiny\"\nstrategies = [\"fixed-0.9\", 3]\nseeds = [1]", "strategies"},
      {"name = \"tiny\"\nstrategies = [\"fixed-0.9\", \"fixed-0.9\"]\nseeds = [1]", "strategies"},
      {"name = \"tiny\"\nstrategies = [\"fixed-0.9\"]\nseeds = [-1]", "seeds"},
      {"name = \"tiny\"\nstrategies = [\"fixed-0.9\"]\nseeds = [\"a\"]", "seeds"},
      {"name = \"tiny\"\nstrategies = [\"fixed-0.9\"]\nseeds = [1, 1]", "seeds"},
  };
  for (const auto& [record, field] : records) {
    const fs::path sweep = make_sweep("record", record);
    const std::string error = usage_error(sweep);
    EXPECT_NE(error.find((sweep / "sweep.toml").string() + ": not a sweep record: " + field),
              std::string::npos)
        << record << ": " << error;
    // Nothing was written beside the sweep (the report of "../escape" went to ROOT/escape).
    for (const auto& entry : fs::directory_iterator(sweep.parent_path()))
      EXPECT_EQ(entry.path().filename(), "tiny") << record;
  }
  EXPECT_EQ(usage_error(make_sweep("record", kGoodRecord)), "no error");
}

TEST(ReportDamaged, AFolderNamedSummaryTomlDoesNotFinishARun) {
  const fs::path sweep = make_sweep("summary", kGoodRecord);
  fs::create_directories(sweep / "fixed-0.9" / "seed1" / "summary.toml");
  std::ofstream(sweep / "fixed-0.9" / "seed2" / "summary.toml") << "gamma = 0.9\n";
  ASSERT_EQ(usage_error(sweep), "no error");
  std::ifstream table(sweep / "report" / "tiny" / "table.csv");
  std::string header, row;
  std::getline(table, header);
  std::getline(table, row);
  EXPECT_EQ(row.rfind("fixed-0.9,2,1,", 0), 0u) << row;  // 2 runs, 1 finished
}

TEST(ReportDamaged, AFinishedRunWithoutEpisodesIsLeftOutWithAWarning) {
  for (const bool as_folder : {false, true}) {
    const fs::path sweep = make_sweep("episodes", kGoodRecord);
    const fs::path run = sweep / "fixed-0.9" / "seed2";
    std::ofstream(run / "summary.toml") << "gamma = 0.9\n";
    fs::remove(run / "episodes.csv");
    if (as_folder) fs::create_directories(run / "episodes.csv");
    testing::internal::CaptureStderr();
    const std::string error = usage_error(sweep);
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_EQ(error, "no error");
    EXPECT_EQ(warnings, fmt::format("gammarl: warning: {}: {}; the run is left out\n", run.string(),
                                    as_folder ? "episodes.csv is not a file"
                                              : "finished (summary.toml) but has no episodes.csv"));
    std::ifstream table(sweep / "report" / "tiny" / "table.csv");
    std::string header, row;
    std::getline(table, header);
    std::getline(table, row);
    EXPECT_EQ(row.rfind("fixed-0.9,1,0,", 0), 0u) << row;  // seed 1 only
  }
  // A run that has only started (episodes.csv with its header, no summary.toml) is quiet.
  const fs::path sweep = make_sweep("episodes", kGoodRecord);
  std::ofstream(sweep / "fixed-0.9" / "seed2" / "episodes.csv") << "episode,env_steps,return\n";
  testing::internal::CaptureStderr();
  EXPECT_EQ(usage_error(sweep), "no error");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace gammarl::experiments
