#include "gammarl/train/learner.hpp"

#include <fmt/format.h>

#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/train/torch_backend.hpp"

namespace gammarl::train {
namespace {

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
    // The agent's A(gamma) costs two critic passes per gradient step: left out for a
    // controller that does not observe it (fixed, progressive) unless sac.log_advantage.
    sac_.set_measure_advantage(sac_.config().log_advantage || controller.observes_advantage());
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

std::vector<double> probe_discounts(const discount::Controller& controller, int64_t probes) {
  if (controller.critics() != discount::Critics::probes) return {};
  std::vector<double> gammas = controller.measured();
  if (!gammas.empty() && static_cast<int64_t>(gammas.size()) != probes)
    throw std::logic_error(fmt::format("{} discount: {} discounts to measure, {} probe critics built",
                                       controller.kind(), gammas.size(), probes));
  return gammas;
}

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
    return torch_backend().make_ppo_learner(config, observation_space, action_space, layout,
                                            ranks);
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
