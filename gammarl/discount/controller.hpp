#pragma once
// The discount factor as a run-time object (shared/design/discount.md): one controller per
// run decides the discount the learner learns with, and which discounts it wants measured;
// the learner measures them and the trainer hands the Measurement to observe() after every
// policy update. A controller knows nothing of networks: how a learner measures (probe
// critics of its own, or extra value heads on the agent's critic) follows from critics().
// Checkpointed whole (state()), logged every update by name (log_values()).
//
// Adding one: docs/architecture.md, "How to add a gamma controller".
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gammarl/core/fields.hpp"
#include "gammarl/discount/measurement.hpp"

namespace gammarl::discount {

struct DiscountConfig {
  // Fixed 0.99 unless a config names a schedule: what every peer library does, and the
  // decisive study found that the adaptive rule does not choose a task's gamma (and costs
  // ~2x per update), so it is asked for by name (configs/ppo/tetris.toml, the sweeps).
  std::string kind = "fixed";  // fixed | progressive | adaptive | bandit | meta
  // fixed
  double gamma = 0.99;  // the constant discount
  // progressive (Francois-Lavet et al. 2015)
  double gamma0 = 0.9;          // starting discount
  double rate = 0.98;           // per epoch: gamma <- 1 - (1 - gamma) * rate
  double gamma_max = 0.99;      // the cap
  int64_t epoch_steps = 10000;  // environment steps per epoch
  double lr_decay = 1.0;        // learning-rate factor per epoch (1: off, the default)
  // adaptive (Kim et al. 2022, as reconstructed in shared/design/discount.md)
  double gamma_lo = 0.5;            // starting learning discount (the low limit)
  double gamma_hi = 0.99;           // starting upper bound
  double step = 0.01;               // c: the largest change per update (0: measure only)
  bool horizon_normalised = false;  // compare (1 - g) A(g) instead of raw A(g)
  // Who measures A(gamma_lo) and A(gamma_hi): "separate" (default) two probe critics of
  // identical architecture and training that share nothing with the agent, so the agent
  // learns exactly as a fixed-gamma agent at gamma_lo; "shared" one extra value head per
  // discount on the agent's own critic (the first implementation, kept as an ablation).
  std::string critic = "separate";
  int64_t warmup = 10;        // updates before the first comparison (the probes fit first)
  int64_t compare_every = 1;  // compare every K updates after the warm-up
  double min_z = 0.0;  // move only when |difference| > min_z standard errors (0: always)
  // bandit (sliding-window UCB over gammas, Agent57's meta-controller; discount/bandit.hpp)
  int64_t bandit_arms = 7;      // gammas, evenly spaced in log 1/(1 - g) ...
  double bandit_lo = 0.5;       // ... from this one
  double bandit_hi = 0.995;     // ... to this one
  int64_t bandit_window = 160;  // plays the UCB statistics look back over
  double bandit_epsilon = 0.5;  // chance of a uniformly random arm
  double bandit_beta = 1.0;     // weight of the exploration bonus
  // meta (meta-gradient, Xu et al. 2018; discount/meta_gradient.hpp)
  double meta_gamma0 = 0.95;      // the starting discount
  double meta_reference = 0.995;  // gamma' of the meta-objective (and of its critic)
  double meta_lr = 3e-3;          // Adam's step size on eta = logit(gamma)
  double meta_lo = 0.5;           // gamma is kept in [meta_lo, meta_hi]
  double meta_hi = 0.999;
};

// Where a learner values the discounts a controller wants measured.
enum class Critics {
  probes,       // critics of their own, trained like the agent's, sharing nothing with it
  agent_heads,  // one value head each on the agent's critic; measured()[0] is gamma()
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string kind() const = 0;
  // The discount to learn with now.
  virtual double gamma() const = 0;
  // The discounts whose advantages the controller wants measured in the next update. With
  // Critics::probes: empty once it no longer adapts (the probe critics then rest and cost
  // nothing). With Critics::agent_heads: the discounts of the agent's value heads for as long
  // as the run lasts, measured()[0] == gamma(). A learner builds its critics for the first
  // answer's size; later answers have that size or (probes) none.
  virtual std::vector<double> measured() const { return {}; }
  virtual Critics critics() const { return Critics::probes; }
  // With Critics::agent_heads: the head the policy learns from, an index into measured()
  // (measured()[learning_head()] == gamma()); a bandit over gammas keeps a head per arm.
  virtual int64_t learning_head() const { return 0; }
  // True: the learner also measures the one-step meta-gradient dJ'/dgamma
  // (Measurement::meta_gradient), the meta-objective's advantages from probe critic 0, which
  // values measured()[0] (the reference discount). Learners that cannot refuse the run.
  virtual bool wants_meta_gradient() const { return false; }
  // False: observe() reads nothing of a measurement but its counts (env_steps, episodes), so
  // a learner for which the agent's A(gamma) is extra work may leave it out (SAC: two critic
  // passes per gradient step; the measurement's advantage is then empty).
  virtual bool observes_advantage() const { return true; }
  // Called once after every policy update that took a gradient step.
  virtual void observe(const Measurement& measurement) = 0;
  // True once gamma will never change again.
  virtual bool frozen() const = 0;
  // Multiplier of the base learning rate (progressive's optional decay; 1 otherwise).
  virtual double learning_rate_scale() const { return 1.0; }
  // Named values logged every update; always "gamma". The trainer adds the measurement's
  // own columns (adv_lo, adv_hi), so a controller does not log those.
  virtual std::vector<std::pair<std::string, double>> log_values() const = 0;
  // Named values for the finished run's summary.toml besides gamma (adaptive: gamma_hi).
  virtual std::vector<std::pair<std::string, double>> summary_values() const { return {}; }
  // The whole state as named numbers, for checkpoints; load_state() restores it.
  virtual std::map<std::string, double> state() const = 0;
  virtual void load_state(const std::map<std::string, double>& state) = 0;
};

// How a learner lays out its critics for a controller: value heads on the agent's critic
// (>= 1) and probe critics (>= 0).
struct CriticLayout {
  int64_t heads = 1, probes = 0;
};
CriticLayout critic_layout(const Controller& controller);

// Every field: its [discount] name, doc and what it allows (core/fields.hpp).
void visit_fields(DiscountConfig& config, FieldVisitor& visitor);
// Checks every field of `config` (whatever its kind), naming the bad one (a FieldError).
void validate(const DiscountConfig& config);
// validate(), then the controller of config.kind; `seed` seeds the controllers that draw
// (the bandit's exploration): the run's seed.
std::unique_ptr<Controller> make_controller(const DiscountConfig& config, uint64_t seed = 0);

}  // namespace gammarl::discount
