#include "gammarl/train/learner.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "gammarl/algos/ppo/ppo.hpp"
#include "gammarl/algos/sac/sac.hpp"
#include "gammarl/core/error.hpp"

namespace gammarl::train {
namespace {

class PpoLearner final : public Learner {
 public:
  PpoLearner(const RunConfig& c, const Space& obs, const Space& act, int64_t heads,
             int64_t probes, dist::Collective& ranks)
      : ppo_(c.ppo, c.network, obs, act, heads, c.seed, ranks) {
    if (probes > 0)  // after the agent: its initial weights are drawn first, as without probes
      probes_ = std::make_unique<ppo::ValueProbes>(obs.shape(), c.network, c.ppo, probes, c.seed,
                                                   ranks);
  }

  int64_t num_envs() const override { return ppo_.config().num_envs; }
  int64_t vector_steps_per_iteration() const override { return ppo_.config().rollout_steps; }
  std::vector<std::string> metric_names() const override {
    return {"learning_rate", "policy_loss",        "value_loss", "entropy",    "approx_kl",
            "clip_fraction", "explained_variance", "epochs",     "td_error_sq",
            "probe_value_loss"};
  }

  IterationResult iterate(VectorEnv& envs, const discount::Schedule& schedule, double progress,
                          const EpisodeCallback& on_episode) override {
    ppo_.collect(envs, on_episode);
    const ppo::PpoConfig& c = ppo_.config();
    const double lr =
        c.learning_rate * (c.anneal_lr ? 1.0 - progress : 1.0) * schedule.learning_rate_scale();
    const ppo::UpdateMetrics m = ppo_.update(schedule.gammas(), lr);
    IterationResult r;
    r.values = {lr,           m.policy_loss,   m.value_loss,         m.entropy,
                m.approx_kl,  m.clip_fraction, m.explained_variance, static_cast<double>(m.epochs),
                m.td_error_sq, 0.0};
    r.advantage_lo = m.mean_advantage[0];
    r.has_hi = m.mean_advantage.size() > 1;
    r.advantage_hi = r.has_hi ? m.mean_advantage[1] : m.mean_advantage[0];
    r.td_error_sq = m.td_error_sq;
    r.moments = m.moments;
    const std::vector<double> probe_gammas = schedule.probe_gammas();
    if (!probe_gammas.empty()) {
      if (!probes_) throw std::logic_error("ppo: the schedule needs probe critics, none built");
      const ppo::ProbeMeasurement p = probes_->measure_and_train(ppo_.rollout(), probe_gammas, lr);
      r.advantage_lo = p.mean_advantage[0];
      r.has_hi = p.mean_advantage.size() > 1;
      r.advantage_hi = r.has_hi ? p.mean_advantage[1] : p.mean_advantage[0];
      r.td_error_sq = p.td_error_sq;
      r.moments = p.moments;
      r.values.back() = p.value_loss;
    }
    return r;
  }

  void act(std::span<const float> observations, int64_t count, bool greedy,
           std::span<int64_t> discrete, std::span<float>) override {
    ppo_.act(observations, count, greedy, discrete);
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
  std::unique_ptr<ppo::ValueProbes> probes_;
};

class SacLearner final : public Learner {
 public:
  SacLearner(const sac::SacConfig& c, uint64_t seed, const Space& obs, const Space& act,
             int64_t heads, int64_t probes, const std::optional<GoalSpec>& goal)
      : sac_(c, obs, act, heads, seed, probes, goal) {}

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

  IterationResult iterate(VectorEnv& envs, const discount::Schedule& schedule, double,
                          const EpisodeCallback& on_episode) override {
    const double lr = sac_.config().learning_rate * schedule.learning_rate_scale();
    const sac::IterationStats s = sac_.run(envs, vector_steps_per_iteration(), schedule.gammas(),
                                           lr, on_episode, schedule.probe_gammas());
    IterationResult r;
    const sac::StepStats& m = s.mean;
    r.learned = s.gradient_steps > 0;
    r.values = {lr,
                static_cast<double>(s.gradient_steps),
                m.critic_loss,
                m.actor_loss,
                m.alpha,
                m.entropy,
                m.q_mean,
                m.td_error_sq,
                s.probe_critic_loss};
    r.advantage_lo = m.advantage[0];
    r.has_hi = m.advantage.size() > 1;
    r.advantage_hi = r.has_hi ? m.advantage[1] : m.advantage[0];
    r.td_error_sq = m.td_error_sq;
    r.moments = m.moments;
    if (s.probe_steps > 0) {
      r.advantage_lo = s.probe_advantage[0];
      r.has_hi = s.probe_advantage.size() > 1;
      r.advantage_hi = r.has_hi ? s.probe_advantage[1] : s.probe_advantage[0];
      r.td_error_sq = s.probe_td_error_sq;
      r.moments = s.probe_moments;
    }
    return r;
  }

  void act(std::span<const float> observations, int64_t count, bool greedy, std::span<int64_t>,
           std::span<float> continuous) override {
    squashed_.resize(continuous.size());
    sac_.act(observations.data(), count, greedy, squashed_.data());
    sac_.to_env_actions(squashed_, continuous);
  }
  void save(const std::string& dir) override { sac_.save(dir); }
  void load(const std::string& dir, bool with_replay) override { sac_.load(dir, with_replay); }
  Rng& rng() override { return sac_.rng(); }

 private:
  sac::Sac sac_;
  std::vector<float> squashed_;
};

}  // namespace

std::unique_ptr<Learner> make_learner(const RunConfig& config, const Space& observation_space,
                                      const Space& action_space, int64_t heads, bool for_training,
                                      int64_t probes, const std::optional<GoalSpec>& goal,
                                      dist::Collective& ranks) {
  if (config.algo == "ppo")
    return std::make_unique<PpoLearner>(config, observation_space, action_space, heads, probes,
                                        ranks);
  if (!ranks.solo())
    throw UsageError(fmt::format(
        "run.algo = '{}' trains in one process: data-parallel training over {} MPI ranks is "
        "built for ppo (run SAC sweeps as one process per run, e.g. gammarl sweep --slurm)",
        config.algo, ranks.size()));
  if (config.algo == "sac") {
    sac::SacConfig c = config.sac;
    if (!for_training) {
      c.buffer_size = 1;  // acting needs no replay memory
      c.her = false;
    }
    return std::make_unique<SacLearner>(c, config.seed, observation_space, action_space, heads,
                                        probes, goal);
  }
  throw UsageError(fmt::format("run.algo = '{}' is invalid: expected ppo or sac", config.algo));
}

int64_t num_envs(const RunConfig& config) {
  return config.algo == "sac" ? config.sac.num_envs : config.ppo.num_envs;
}

}  // namespace gammarl::train
