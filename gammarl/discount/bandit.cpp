#include "gammarl/discount/bandit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gammarl::discount {

std::vector<double> bandit_arms(double lo, double hi, int64_t count) {
  std::vector<double> arms;
  const double a = std::log(1.0 / (1.0 - lo)), b = std::log(1.0 / (1.0 - hi));
  for (int64_t k = 0; k < count; ++k) {
    const double t = count == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(count - 1);
    arms.push_back(1.0 - std::exp(-(a + t * (b - a))));
  }
  arms.back() = hi;  // exact ends
  arms.front() = lo;
  return arms;
}

BanditController::BanditController(const DiscountConfig& c, uint64_t seed)
    : arms_(bandit_arms(c.bandit_lo, c.bandit_hi, c.bandit_arms)),
      window_(static_cast<size_t>(c.bandit_window)),
      epsilon_(c.bandit_epsilon),
      beta_(c.bandit_beta),
      rng_(seed ^ 0xba4d17c0ffeeULL) {}

void BanditController::observe(const Measurement& m) {
  last_ = {-1, 0.0};
  if (m.episodes == 0) return;  // nothing ended: the arm plays on
  last_ = {arm_, m.episode_return_sum / static_cast<double>(m.episodes)};
  recent_.push_back(last_);
  if (recent_.size() > window_) recent_.pop_front();
  ++plays_;
  arm_ = choose();
}

int64_t BanditController::choose() {
  const auto K = static_cast<int64_t>(arms_.size());
  if (plays_ < K) return plays_;  // each arm once first, in order
  // The draw happens every time, so the stream advances the same whatever is chosen.
  const bool explore = rng_.uniform() < epsilon_;
  const auto random_arm = static_cast<int64_t>(rng_.uniform_int(static_cast<uint32_t>(K)));
  if (explore) return random_arm;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Play& p : recent_) lo = std::min(lo, p.reward), hi = std::max(hi, p.reward);
  const double scale = hi > lo ? hi - lo : 1.0;
  std::vector<double> sum(static_cast<size_t>(K), 0.0);
  std::vector<int64_t> count(static_cast<size_t>(K), 0);
  for (const Play& p : recent_) {
    sum[static_cast<size_t>(p.arm)] += (p.reward - lo) / scale;
    ++count[static_cast<size_t>(p.arm)];
  }
  const double log_n = std::log(static_cast<double>(recent_.size()));
  int64_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int64_t a = 0; a < K; ++a) {
    const auto n = static_cast<double>(count[static_cast<size_t>(a)]);
    const double score = n == 0 ? std::numeric_limits<double>::infinity()
                                : sum[static_cast<size_t>(a)] / n + beta_ * std::sqrt(log_n / n);
    if (score > best_score) best = a, best_score = score;  // ties: the lower arm
  }
  return best;
}

// gamma and arm: the next update's (as every controller logs the discount after its
// update); played_arm and played_return: the play this update recorded (empty if none
// ended); arm_plays: the next arm's plays in the window.
std::vector<std::pair<std::string, double>> BanditController::log_values() const {
  int64_t n = 0;
  for (const Play& p : recent_) n += p.arm == arm_;
  const bool played = last_.arm >= 0;
  return {{"gamma", gamma()},
          {"arm", static_cast<double>(arm_)},
          {"arm_plays", static_cast<double>(n)},
          {"played_arm", played ? static_cast<double>(last_.arm) : std::nan("")},
          {"played_return", played ? last_.reward : std::nan("")}};
}

// Named numbers: the arm, the play count, the random stream as 32-bit halves (exact in a
// double), and the window's plays in order.
std::map<std::string, double> BanditController::state() const {
  std::map<std::string, double> s = {{"arm", static_cast<double>(arm_)},
                                     {"plays", static_cast<double>(plays_)},
                                     {"window", static_cast<double>(recent_.size())},
                                     {"last_arm", static_cast<double>(last_.arm)},
                                     {"last_return", last_.reward}};
  const Rng::State r = rng_.state();
  for (size_t i = 0; i < r.size(); ++i) {
    s[fmt::format("rng{}_hi", i)] = static_cast<double>(r[i] >> 32);
    s[fmt::format("rng{}_lo", i)] = static_cast<double>(r[i] & 0xffffffffULL);
  }
  for (size_t k = 0; k < recent_.size(); ++k) {
    s[fmt::format("play{}_arm", k)] = static_cast<double>(recent_[k].arm);
    s[fmt::format("play{}_reward", k)] = recent_[k].reward;
  }
  return s;
}

void BanditController::load_state(const std::map<std::string, double>& s) {
  arm_ = static_cast<int64_t>(s.at("arm"));
  plays_ = static_cast<int64_t>(s.at("plays"));
  Rng::State r{};
  for (size_t i = 0; i < r.size(); ++i)
    r[i] = (static_cast<uint64_t>(s.at(fmt::format("rng{}_hi", i))) << 32) |
           static_cast<uint64_t>(s.at(fmt::format("rng{}_lo", i)));
  rng_.set_state(r);
  last_ = {static_cast<int64_t>(s.at("last_arm")), s.at("last_return")};
  recent_.clear();
  const auto n = static_cast<size_t>(s.at("window"));
  for (size_t k = 0; k < n; ++k)
    recent_.push_back({static_cast<int64_t>(s.at(fmt::format("play{}_arm", k))),
                       s.at(fmt::format("play{}_reward", k))});
}

}  // namespace gammarl::discount
