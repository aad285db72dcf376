#include "gammarl/train/learner.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/algos/ppo/value_probe.hpp"
#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/core/error.hpp"

namespace gammarl::train {
namespace {

// The discounts of the agent critic's value heads for the next update: the learning
// discount alone, or with Critics::agent_heads the controller's measured discounts (the
// first is its gamma()).
std::vector<double> head_discounts(const discount::Controller& controller, int64_t heads) {
  if (controller.critics() != discount::Critics::agent_heads) return {controller.gamma()};
  std::vector<double> gammas = controller.measured();
  const int64_t learning = controller.learning_head();
  if (static_cast<int64_t>(gammas.size()) != heads || learning < 0 || learning >= heads ||
      gammas[static_cast<size_t>(learning)] != controller.gamma())
    throw std::logic_error(fmt::format(
        "{} discount: {} discounts for the agent's {} value heads, head {} its gamma",
        controller.kind(), gammas.size(), heads, learning));
  return gammas;
}

// The discounts the probe critics value next (none: they rest).
std::vector<double> probe_discounts(const discount::Controller& controller, int64_t probes) {
  if (controller.critics() != discount::Critics::probes) return {};
  std::vector<double> gammas = controller.measured();
  if (!gammas.empty() && static_cast<int64_t>(gammas.size()) != probes)
    throw std::logic_error(fmt::format("{} discount: {} discounts to measure, {} probe critics built",
                                       controller.kind(), gammas.size(), probes));
  return gammas;
}

class PpoLearner final : public Learner {
 public:
  PpoLearner(const RunConfig& c, const Space& obs, const Space& act,
             const discount::CriticLayout& layout, dist::Collective& ranks)
      : ppo_(c.ppo, c.network, obs, act, layout.heads, c.seed, ranks), heads_(layout.heads) {
    if (layout.probes > 0)  // after the agent: its initial weights are drawn first, as without probes
      probes_ = std::make_unique<ppo::ValueProbes>(obs.shape(), c.network, c.ppo, layout.probes,
                                                   c.seed, ranks);
  }

  int64_t num_envs() const override { return ppo_.config().num_envs; }
  int64_t vector_steps_per_iteration() const override { return ppo_.config().rollout_steps; }
  std::vector<std::string> metric_names() const override {
    return {"learning_rate", "policy_loss",        "value_loss", "entropy",    "approx_kl",
            "clip_fraction", "explained_variance", "epochs",     "td_error_sq",
            "probe_value_loss"};
  }

  IterationResult iterate(VectorEnv& envs, const discount::Controller& controller,
                          double progress, const EpisodeCallback& on_episode) override {
    ppo_.set_reward_discount(controller.gamma());
    ppo_.collect(envs, on_episode);
    const ppo::PpoConfig& c = ppo_.config();
    const double lr =
        c.learning_rate * (c.anneal_lr ? 1.0 - progress : 1.0) * controller.learning_rate_scale();
    // The probes first: they measure the rollout as collected and share nothing with the
    // agent, so the order changes no number, and the meta-gradient needs their A(gamma').
    IterationResult r;
    double probe_value_loss = 0.0;
    const std::vector<double> probe_gammas =
        probe_discounts(controller, probes_ ? probes_->count() : 0);
    std::optional<ppo::ProbeMeasurement> probed;
    if (!probe_gammas.empty())
      probed = probes_->measure_and_train(ppo_.rollout(), probe_gammas, lr);
    std::span<const float> meta_advantages;
    if (controller.wants_meta_gradient()) {
      if (!probed)
        throw std::logic_error(fmt::format("{} discount: a meta-gradient without its critic",
                                           controller.kind()));
      meta_advantages = probes_->advantages(0);
    }
    ppo::UpdateMetrics m = ppo_.update(head_discounts(controller, heads_), lr,
                                       learning_head(controller), meta_advantages);
    if (probed) {
      r.measurement = std::move(probed->measurement);
      r.measurement.meta_gradient = m.measurement.meta_gradient;
      probe_value_loss = probed->value_loss;
    } else {
      r.measurement = m.measurement;
    }
    r.metrics = {{"learning_rate", lr},
                 {"policy_loss", m.loss.policy},
                 {"value_loss", m.loss.value},
                 {"entropy", m.loss.entropy},
                 {"approx_kl", m.loss.approx_kl},
                 {"clip_fraction", m.loss.clip_fraction},
                 {"explained_variance", m.explained_variance},
                 {"epochs", static_cast<double>(m.epochs)},
                 {"td_error_sq", m.measurement.td_error_sq},
                 {"probe_value_loss", probe_value_loss}};
    return r;
  }

  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<int64_t> discrete, std::span<float> continuous,
           const ActDetails& details) override {
    if (ppo_.continuous())
      ppo_.act(observations, count, greedy, continuous, details.values, details.head,
               details.log_probs);
    else
      ppo_.act(observations, count, greedy, discrete, details.values, details.head,
               details.log_probs);
  }
  void save(const std::string& dir) override {
    ppo_.save(dir);
    if (probes_) probes_->save(dir + "/probes.pt");
  }
  void load(const std::string& dir, bool) override {
    ppo_.load(dir);
    if (!probes_) return;
    if (!std::filesystem::exists(dir + "/probes.pt"))
      throw UsageError(fmt::format(
          "checkpoint '{}' has no probes.pt: it was written without the adaptive discount's "
          "probe critics (discount.critic = separate); resume it with discount.critic = shared",
          dir));
    probes_->load(dir + "/probes.pt");
  }
  Rng& rng() override { return ppo_.rng(); }
  uint64_t checksum() const override {
    return ppo_.checksum() * 0x9e3779b97f4a7c15ULL ^ (probes_ ? probes_->checksum() : 0);
  }

 private:
  ppo::Ppo ppo_;
  int64_t heads_;
  std::unique_ptr<ppo::ValueProbes> probes_;
};

class SacLearner final : public Learner {
 public:
  SacLearner(const sac::SacConfig& c, uint64_t seed, const Space& obs, const Space& act,
             const discount::CriticLayout& layout, const std::optional<GoalSpec>& goal)
      : sac_(c, obs, act, layout.heads, seed, layout.probes, goal), layout_(layout) {}

  int64_t num_envs() const override { return sac_.config().num_envs; }
  int64_t vector_steps_per_iteration() const override {
    const sac::SacConfig& c = sac_.config();
    return std::max<int64_t>(1, (c.adapt_every + c.num_envs - 1) / c.num_envs);
  }
  std::vector<std::string> metric_names() const override {
    return {"learning_rate", "gradient_steps", "critic_loss", "actor_loss",
            "alpha",         "entropy",        "q_mean",      "td_error_sq",
            "probe_critic_loss"};
  }

  IterationResult iterate(VectorEnv& envs, const discount::Controller& controller, double,
                          const EpisodeCallback& on_episode) override {
    const double lr = sac_.config().learning_rate * controller.learning_rate_scale();
    const sac::IterationStats s =
        sac_.run(envs, vector_steps_per_iteration(), head_discounts(controller, layout_.heads),
                 lr, on_episode, probe_discounts(controller, layout_.probes),
                 learning_head(controller), controller.wants_meta_gradient());
    IterationResult r;
    const sac::StepStats& m = s.mean;
    r.learned = s.gradient_steps > 0;
    r.metrics = {{"learning_rate", lr},
                 {"gradient_steps", static_cast<double>(s.gradient_steps)},
                 {"critic_loss", m.critic_loss},
                 {"actor_loss", m.actor_loss},
                 {"alpha", m.alpha},
                 {"entropy", m.entropy},
                 {"q_mean", m.q_mean},
                 {"td_error_sq", m.measurement.td_error_sq},
                 {"probe_critic_loss", s.probe_critic_loss}};
    r.measurement = s.probe_steps > 0 ? s.probe_measurement : m.measurement;
    r.measurement.meta_gradient = s.meta_gradient;
    return r;
  }

  void act(std::span<const float> observations, int64_t count, bool greedy, std::span<int64_t>,
           std::span<float> continuous, const ActDetails& details) override {
    if (details.wanted())
      throw UsageError(
          "a SAC policy has no state value or log-probability to report here: its critics value "
          "state-action pairs (ask for the actions only)");
    squashed_.resize(continuous.size());
    sac_.act(observations.data(), count, greedy, squashed_.data());
    sac_.to_env_actions(squashed_, continuous);
  }
  void save(const std::string& dir) override { sac_.save(dir); }
  void load(const std::string& dir, bool with_replay) override { sac_.load(dir, with_replay); }
  Rng& rng() override { return sac_.rng(); }

 private:
  sac::Sac sac_;
  discount::CriticLayout layout_;
  std::vector<float> squashed_;
};

}  // namespace

int64_t learning_head(const discount::Controller& controller) {
  return controller.critics() == discount::Critics::agent_heads ? controller.learning_head() : 0;
}

std::unique_ptr<Learner> make_learner(const RunConfig& config, const Space& observation_space,
                                      const Space& action_space,
                                      const discount::CriticLayout& layout, bool for_training,
                                      const std::optional<GoalSpec>& goal,
                                      dist::Collective& ranks) {
  if (config.algo == "ppo") {
    if (config.discount.kind == "meta" && !ranks.solo())
      throw UsageError(fmt::format(
          "discount.kind = 'meta' trains in one process: its meta-gradient is not pooled over "
          "data-parallel ranks ({} here); run it without mpirun",
          ranks.size()));
    return std::make_unique<PpoLearner>(config, observation_space, action_space, layout, ranks);
  }
  if (!ranks.solo())
    throw UsageError(fmt::format(
        "run.algo = '{}' trains in one process: data-parallel training over {} MPI ranks is "
        "built for ppo (run SAC sweeps as one process per run, e.g. gammarl sweep --slurm)",
        config.algo, ranks.size()));
  if (config.algo == "sac") {
    const sac::SacConfig c = for_training ? config.sac : sac::for_acting(config.sac);
    return std::make_unique<SacLearner>(c, config.seed, observation_space, action_space, layout,
                                        goal);
  }
  throw UsageError(fmt::format("run.algo = '{}' is invalid: expected ppo or sac", config.algo));
}

int64_t num_envs(const RunConfig& config) {
  return config.algo == "sac" ? config.sac.num_envs : config.ppo.num_envs;
}

}  // namespace gammarl::train
