#include "gammarl/nn/torch_io.hpp"
#include "gammarl/algos/ppo/value_probe.hpp"

#include <fmt/format.h>

#include <numeric>

#include "gammarl/algos/ppo/fast_actor_critic.hpp"
#include "gammarl/core/error.hpp"
#include "gammarl/core/files.hpp"

namespace gammarl::ppo {

ValueProbes::ValueProbes(const std::vector<int64_t>& obs_shape, const nn::NetworkConfig& network,
                         const PpoConfig& ppo, int64_t count, uint64_t seed,
                         dist::Collective& ranks)
    : obs_shape_(obs_shape),
      network_(network),
      ppo_(ppo),
      rng_(seed ^ 0x70b3c0de5eedULL),
      ranks_(&ranks) {
  for (int64_t d : obs_shape_) obs_size_ *= d;
  // LibTorch's global generator draws the initial weights. Its state is put back afterwards,
  // so building the probes changes nothing the agent may draw later.
  auto generator = at::detail::getDefaultCPUGenerator();
  const torch::Tensor saved = generator.get_state();
  torch::manual_seed(seed ^ 0x0b5e77e5ULL);
  for (int64_t p = 0; p < count; ++p) {
    Probe probe;
    probe.torso = nn::Torso(obs_shape_, network);
    probe.head = torch::nn::Linear(probe.torso->out_dim(), 1);
    nn::orthogonal_init(*probe.head, 1.0);
    bind(probe);
    probes_.push_back(std::move(probe));
  }
  generator.set_state(saved);
}

uint64_t ValueProbes::checksum() const {
  StreamingChecksum hash;
  for (const Probe& probe : probes_)
    hash.update_value(probe.fast->params.checksum());
  hash.update_value(rng_.state());
  return hash.digest();
}

void ValueProbes::bind(Probe& probe) {
  torch::OrderedDict<std::string, torch::Tensor> named;
  for (const auto& item : probe.torso->named_parameters()) named.insert("torso." + item.key(), item.value());
  for (const auto& item : probe.head->named_parameters()) named.insert("head." + item.key(), item.value());
  auto fast = std::make_unique<FastProbe>(FastProbe{nn::BoundParameters(named, ppo_.adam_eps), {}, {}});
  fast->torso = nn::FastTorso(fast->params.table(), "torso.", obs_shape_, network_);
  fast->head = nn::DenseStack({nn::dense_layer(fast->params.table(), "head")}, nn::Activation::relu);
  fast->params.reduce_over(*ranks_);
  probe.fast = std::move(fast);
}

void ValueProbes::values(Probe& probe, std::span<const float> observations, float* out) {
  const int64_t count = static_cast<int64_t>(observations.size()) / obs_size_;
  if (count == 0) return;
  probe.fast->torso.forward(observations.data(), count);
  probe.fast->head.forward(probe.fast->torso.output(), count);
  std::copy_n(probe.fast->head.output(), count, out);
}

double ValueProbes::train(Probe& probe, std::span<const int64_t> rows, int64_t count,
                               std::span<const float> obs, const float* targets,
                               double learning_rate) {
  FastProbe& f = *probe.fast;
  const auto M = static_cast<int64_t>(rows.size());
  if (M == 0) {  // a rank with no row of this minibatch: it still takes part in the step
    f.params.zero_gradients();
    f.params.clip_and_step(learning_rate, ppo_.max_grad_norm);
    return 0.0;
  }
  mb_obs_.resize(static_cast<size_t>(M * obs_size_));
  for (int64_t r = 0; r < M; ++r)
    std::copy_n(obs.begin() + rows[r] * obs_size_, obs_size_, mb_obs_.begin() + r * obs_size_);
  f.torso.forward(mb_obs_.data(), M);
  f.head.forward(f.torso.output(), M);
  d_values_.resize(static_cast<size_t>(M));
  double loss = 0;
  for (int64_t r = 0; r < M; ++r) {
    const double e = f.head.output()[r] - targets[rows[r]];
    loss += 0.5 * e * e / static_cast<double>(count);
    d_values_[r] = static_cast<float>(e / static_cast<double>(count));
  }
  d_features_.resize(static_cast<size_t>(M * f.torso.out_dim()));
  f.head.backward(f.torso.output(), d_values_.data(), M, true, d_features_.data());
  f.torso.backward(mb_obs_.data(), d_features_.data(), M);
  f.params.clip_and_step(learning_rate, ppo_.max_grad_norm);
  return loss;
}

ProbeMeasurement ValueProbes::measure_and_train(const RolloutView& r,
                                                const std::vector<double>& gammas,
                                                double learning_rate) {
  if (gammas.size() != probes_.size())
    throw std::invalid_argument(
        fmt::format("ValueProbes: {} discounts for {} probes", gammas.size(), probes_.size()));
  const int64_t N = r.envs, T = r.steps, B = T * N, P = count();
  const auto plane = static_cast<size_t>(B);
  // B: this rank's rows; BG: the whole rollout's over every rank (ppo/data_parallel.hpp).
  dist::Collective& ranks = *ranks_;
  const RolloutShard shard{T, N, ranks.rank(), ranks.size()};
  const int64_t BG = shard.global_rows();
  values_.assign(plane * static_cast<size_t>(P), 0.0f);
  next_values_.assign(plane * static_cast<size_t>(P), 0.0f);
  advantages_.assign(plane * static_cast<size_t>(P), 0.0f);
  returns_.assign(plane * static_cast<size_t>(P), 0.0f);
  ProbeMeasurement out;

  // 1. Values of the rollout under each probe, then GAE with the probe's own discount.
  for (int64_t p = 0; p < P; ++p) {
    Probe& probe = probes_[static_cast<size_t>(p)];
    float* v = values_.data() + p * B;
    std::vector<float> last(static_cast<size_t>(N)), finals(r.truncated_rows.size());
    values(probe, r.observations, v);
    values(probe, r.last_observations, last.data());
    values(probe, r.truncated_finals, finals.data());
    assemble_next_values(r, {std::span<const float>(v, plane), last, finals},
                         std::span(next_values_).subspan(p * plane, plane));
  }
  out.measurement = measure_advantages(r, values_, next_values_, gammas, ppo_.gae_lambda,
                                       advantages_, returns_, ranks);

  // 2. Training: every probe sees the same minibatches in the same order (0.5 MSE to its
  // own GAE returns, the agent's epochs, minibatches, learning rate and gradient clip).
  const int64_t minibatch = BG / ppo_.minibatches;
  std::vector<int64_t> order(static_cast<size_t>(BG));
  std::iota(order.begin(), order.end(), 0);
  int64_t steps = 0;
  for (int64_t epoch = 0; epoch < ppo_.epochs; ++epoch) {
    for (int64_t i = BG - 1; i > 0; --i)
      std::swap(order[i], order[rng_.uniform_int(static_cast<uint32_t>(i + 1))]);
    for (int64_t m = 0; m < ppo_.minibatches; ++m) {
      const std::span<const int64_t> global(order.data() + m * minibatch,
                                            static_cast<size_t>(minibatch));
      shard.local_rows(global, local_rows_);
      for (int64_t p = 0; p < P; ++p) {
        out.value_loss += train(probes_[static_cast<size_t>(p)], local_rows_, minibatch,
                                r.observations, returns_.data() + p * B, learning_rate);
        ++steps;
      }
    }
  }
  if (!ranks.solo()) out.value_loss = ranks.sum(out.value_loss);  // every rank's share
  if (steps > 0) out.value_loss /= static_cast<double>(steps);
  return out;
}

void ValueProbes::save(const std::string& path) {
  torch::serialize::OutputArchive archive;
  for (size_t p = 0; p < probes_.size(); ++p) {
    torch::serialize::OutputArchive torso, head, optimizer;
    probes_[p].torso->save(torso);
    probes_[p].head->save(head);
    const auto state = probes_[p].fast->params.optimizer_state();
    optimizer.write("exp_avg", state[0]);
    optimizer.write("exp_avg_sq", state[1]);
    optimizer.write("step", state[2]);
    archive.write(fmt::format("torso{}", p), torso);
    archive.write(fmt::format("head{}", p), head);
    archive.write(fmt::format("optimizer{}", p), optimizer);
  }
  std::vector<int64_t> words;  // the u64 words, bit for bit
  for (uint64_t w : rng_.state()) words.push_back(static_cast<int64_t>(w));
  archive.write("rng", torch::tensor(words));
  nn::save_archive(path, [&](std::ostream& out) { archive.save_to(out); });
}

void ValueProbes::load(const std::string& path) {
  try {
    load_probes(path);
  } catch (const c10::Error& e) {  // one line naming the file, not LibTorch's stack trace
    throw std::runtime_error(fmt::format("cannot read '{}': {}", path, nn::torch_message(e)));
  }
}

void ValueProbes::load_probes(const std::string& path) {
  torch::serialize::InputArchive archive;
  nn::load_archive(path, [&](std::istream& in) { archive.load_from(in); });
  for (size_t p = 0; p < probes_.size(); ++p) {
    torch::serialize::InputArchive torso, head, optimizer;
    archive.read(fmt::format("torso{}", p), torso);
    archive.read(fmt::format("head{}", p), head);
    archive.read(fmt::format("optimizer{}", p), optimizer);
    probes_[p].torso->load(torso);
    probes_[p].head->load(head);
    torch::Tensor probe_state;
    if (!optimizer.try_read("exp_avg", probe_state))
      throw UsageError(fmt::format(
          "'{}' holds probe critics of PPO's LibTorch training path (removed): gammarl built "
          "from git b80bb05 or earlier resumes it",
          path));
    // Loading points the parameter tensors at new storage: bind the fast path again.
    bind(probes_[p]);
    std::vector<torch::Tensor> state(3);
    optimizer.read("exp_avg", state[0]);
    optimizer.read("exp_avg_sq", state[1]);
    optimizer.read("step", state[2]);
    probes_[p].fast->params.load_optimizer_state(state, path);
  }
  torch::Tensor words;
  archive.read("rng", words);
  Rng::State state{};
  for (size_t i = 0; i < state.size(); ++i)
    state[i] = static_cast<uint64_t>(words[static_cast<int64_t>(i)].item<int64_t>());
  rng_.set_state(state);
}

}  // namespace gammarl::ppo
