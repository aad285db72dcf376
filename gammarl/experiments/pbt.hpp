#pragma once
// `gammarl pbt`: population-based training of the discount (discount/population.hpp for the
// rule; docs/discount.md). Each member is an ordinary `gammarl train` run at a fixed gamma in
// OUT/members/member<M>, trained after a burn-in of pbt.warmup updates (round -1 of pbt.csv)
// in rounds of pbt.interval updates (--stop-after-updates, then --resume: the exact resume
// machinery); after each round the members are ranked by the mean
// return of the episodes they finished in it, and each bottom member's latest checkpoint gets
// a top member's learner files (weights and optimiser state; its own environments, random
// streams, logs and replay buffer stay) and that member's gamma perturbed, as the fixed
// controller's state. Every decision is a row of OUT/pbt.csv. At the end the member with the
// best last round is the population's result: its config.toml, episodes.csv, updates.csv,
// timing.csv and summary.toml are copied to OUT, so OUT reads as one run (a sweep's strategy
// pbt). Re-running the same command continues an interrupted population exactly: each
// round's draws come from the run seed and the round alone, and a round already in pbt.csv
// is not done again.
#include <cstdint>
#include <string>
#include <vector>

namespace gammarl::experiments {

struct PbtOptions {
  std::string config;                  // the base run config (TOML)
  std::vector<std::string> overrides;  // --set, pbt.* included
  std::string out_dir;
  std::string executable;  // gammarl, for the members' trainings
  // Members trained at once: 1 trains them one after the other in this process (no process
  // start per round); more start `gammarl train` processes.
  int jobs = 1;
  bool progress = true;    // a line per round on stderr
};

struct PbtResult {
  int64_t rounds = 0;       // exploit rounds done (in all calls)
  int64_t exploits = 0;     // copies made (in all calls)
  int64_t best_member = -1; // at the end (-1: not finished)
  bool finished = false;
  bool interrupted = false;  // Ctrl-C or SIGTERM: stopped cleanly, resumable
};

PbtResult run_pbt(const PbtOptions& options);

}  // namespace gammarl::experiments
