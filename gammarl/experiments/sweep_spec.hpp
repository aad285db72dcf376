#pragma once
// A sweep file (configs/paper/*.toml): one experiment of the paper as a grid of runs,
// every discount strategy x every seed, each run a `gammarl train` of one base config with
// a few overrides. Scales (quick, paper) add their own overrides (training length).
//
//   [sweep]
//   name = "tetris"
//   config = "../ppo/tetris.toml"   # relative to the sweep file
//   strategies = ["fixed-0.5", "fixed-0.75", "fixed-0.85", "fixed-0.99", "progressive", "adaptive",
//                 "frozen-control"]
//   seeds = [1, 2, 3, 4, 5]
//   metric = "lines_cleared"        # episodes.csv column drawn and tabulated
//   curve = "per-episode"           # or "ratio-last-10": the metric's mean over the last 10
//   episodes set = []                        # overrides for every run [scale.quick] set =
//   ["run.total_steps=300000"]
//   [strategy.adaptive-z2]          # a strategy of the file's own, listed in strategies
//   set = ["discount.kind=adaptive", "discount.critic=separate", "discount.min_z=2"]
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gammarl::experiments {

// frozen-control: a fixed gamma per seed, the gamma where that seed's adaptive run ended. It
// asks whether adapting helped, or only the gamma adaptive landed on (docs/paper-reproduction.md).
inline constexpr const char* kFrozenControl = "frozen-control";

struct Strategy {
  // fixed-0.99 | progressive | adaptive | adaptive-shared | frozen-control, or the name of a
  // [strategy.NAME] table of the sweep file
  std::string name;
  std::vector<std::string> overrides;  // what it sets in [discount]
  // frozen-control: discount.gamma is only known once the seed's adaptive run has finished,
  // so the sweep adds it when it launches the run.
  bool gamma_from_adaptive = false;
  // pbt, or a [strategy.NAME] that sets a pbt.* field: each run is a population (`gammarl pbt`,
  // experiments/pbt.hpp) whose best member is the run.
  bool population = false;
};

struct SweepSpec {
  std::string source;  // the sweep file
  std::string name;
  std::string config;  // the base run config, resolved against the sweep file's folder
  std::vector<Strategy> strategies;
  std::vector<uint64_t> seeds;
  std::string metric;
  std::string curve = "per-episode";
  std::vector<std::string> overrides;                      // every run
  std::map<std::string, std::vector<std::string>> scales;  // scale -> its overrides
};

// One run of a sweep: its folder (relative to the sweep's output folder) and its overrides.
struct RunPlan {
  std::string strategy;
  uint64_t seed = 0;
  std::string dir;                     // "<strategy>/seed<N>"
  std::vector<std::string> overrides;  // base overrides, scale, strategy, run.seed
  // frozen-control: the run folder ("adaptive/seed<N>") whose summary.toml gives the gamma
  // (added as discount.gamma when the run is launched); empty for every other strategy.
  std::string gamma_from;
  bool population = false;  // run with `gammarl pbt` (Strategy::population)
};

// "fixed-G" (0 < G < 1), "progressive", "adaptive", "adaptive-shared" (the ablation: shared
// critic, no warm-up) or "frozen-control"; throws UsageError
// naming what is allowed. (That frozen-control needs adaptive in the same sweep is checked by
// parse_sweep.)
Strategy parse_strategy(const std::string& name);

// Seeds from the command line (`sweep --seeds`): "1-10", "1,3,5", "1-4,8": integers >= 0 and
// ranges LOW-HIGH (LOW <= HIGH) separated by commas, no seed twice, at most kMaxSeeds in all.
// Throws UsageError naming --seeds, the bad value and what is allowed.
inline constexpr uint64_t kMaxSeeds = 10000;
std::vector<uint64_t> parse_seed_list(const std::string& text);

// Reads and checks a sweep file; errors name the file, the field, the bad value and what is
// allowed.
SweepSpec load_sweep(const std::string& path);
SweepSpec parse_sweep(const std::string& toml_text, const std::string& source);

// The runs of a sweep at a scale, strategies outer (in the file's order, except that
// frozen-control comes right after adaptive, whose results it needs), seeds inner. Throws
// UsageError for a scale the file does not define.
std::vector<RunPlan> plan_runs(const SweepSpec& spec, const std::string& scale);

}  // namespace gammarl::experiments
