#pragma once
// A sliding-window UCB bandit over gammas, the meta-controller of Agent57 (Badia et al.
// 2020; shared/design/controllers.md). Arms: `arms` discounts spaced evenly in the horizon's
// logarithm, log 1/(1 - g), from `bandit_lo` to `bandit_hi`. Each policy update (a PPO
// rollout, a SAC iteration of adapt_every steps) plays one arm: the policy learns from that
// arm's value head. The arm's reward is the mean undiscounted return of the episodes that
// ended while it was played (an update in which none ended keeps the arm and records
// nothing). Every arm is played once first; then, with probability epsilon, a uniformly
// random arm, else the arm maximising
//   window mean of its rewards + beta sqrt(log N / n),
// over the last `window` plays (N plays in all, n of the arm; an arm absent from the window
// is played first).
//
// What is ours (docs/discount.md): one arm per update for all environments (Agent57 gives
// each actor an arm per episode); rewards scaled to [0, 1] by the window's smallest and
// largest before the UCB rule (returns differ by task; Agent57's beta assumes a known
// scale); the critic serves every arm with one value head per arm on the agent's critic
// (Agent57 conditions its network on the arm).
#include <cstdint>
#include <deque>

#include "gammarl/core/rng.hpp"
#include "gammarl/discount/controller.hpp"

namespace gammarl::discount {

class BanditController final : public Controller {
 public:
  BanditController(const DiscountConfig& config, uint64_t seed);
  std::string kind() const override { return "bandit"; }
  double gamma() const override { return arms_[static_cast<size_t>(arm_)]; }
  std::vector<double> measured() const override { return arms_; }
  Critics critics() const override { return Critics::agent_heads; }
  int64_t learning_head() const override { return arm_; }
  void observe(const Measurement& measurement) override;
  bool frozen() const override { return false; }
  std::vector<std::pair<std::string, double>> log_values() const override;
  std::map<std::string, double> state() const override;
  void load_state(const std::map<std::string, double>& state) override;

  const std::vector<double>& arms() const { return arms_; }
  int64_t arm() const { return arm_; }

 private:
  struct Play {
    int64_t arm;
    double reward;
  };
  int64_t choose();  // the next arm, after the window changed

  std::vector<double> arms_;
  size_t window_;
  double epsilon_, beta_;
  Rng rng_;
  int64_t arm_ = 0;
  int64_t plays_ = 0;  // plays with a reward, over the run
  std::deque<Play> recent_;
  Play last_{-1, 0.0};  // the play the last observe() recorded (arm -1: none)
};

// The arms: `count` discounts from lo to hi, spaced evenly in log 1/(1 - g).
std::vector<double> bandit_arms(double lo, double hi, int64_t count);

}  // namespace gammarl::discount
