#include "gammarl/train/ppo_learner.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/algos/ppo/value_probe.hpp"
#include "gammarl/core/error.hpp"

namespace gammarl::train {
namespace {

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

}  // namespace

std::unique_ptr<Learner> make_ppo_learner(const RunConfig& config, const Space& observation_space,
                                          const Space& action_space,
                                          const discount::CriticLayout& layout,
                                          dist::Collective& ranks) {
  return std::make_unique<PpoLearner>(config, observation_space, action_space, layout, ranks);
}

}  // namespace gammarl::train
