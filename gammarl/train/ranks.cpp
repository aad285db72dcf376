#include "gammarl/train/ranks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "gammarl/core/error.hpp"
#include "gammarl/core/serialize.hpp"

namespace gammarl::train {
namespace {

std::string to_string(const std::vector<uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }
std::vector<uint8_t> to_bytes(const std::string& text) { return {text.begin(), text.end()}; }

}  // namespace

std::vector<EpisodeAt> gather_episodes(const std::vector<EpisodeAt>& mine,
                                       dist::Collective& ranks) {
  if (ranks.solo()) return mine;
  StateWriter out;
  out.write<uint64_t>(mine.size());
  for (const EpisodeAt& e : mine) {
    out.write(e.step);
    out.write(e.record.env_index);
    out.write(e.record.episode_return);
    out.write(e.record.length);
    out.write<uint8_t>(e.record.terminated);
    out.write<uint8_t>(e.record.truncated);
    out.write_vector(e.record.metrics);
  }
  std::vector<EpisodeAt> all;
  for (const std::string& part : ranks.gather(to_string(out.data()))) {
    const std::vector<uint8_t> bytes = to_bytes(part);
    StateReader in(bytes);
    const auto count = in.read<uint64_t>();
    for (uint64_t k = 0; k < count; ++k) {
      EpisodeAt e;
      e.step = in.read<int64_t>();
      e.record.env_index = in.read<int64_t>();
      e.record.episode_return = in.read<double>();
      e.record.length = in.read<int64_t>();
      e.record.terminated = in.read<uint8_t>() != 0;
      e.record.truncated = in.read<uint8_t>() != 0;
      e.record.metrics = in.read_vector<double>();
      all.push_back(std::move(e));
    }
  }
  // Rank order already is environment order within a step.
  std::stable_sort(all.begin(), all.end(),
                   [](const EpisodeAt& a, const EpisodeAt& b) { return a.step < b.step; });
  return all;
}

std::vector<uint8_t> gather_env_states(const std::vector<uint8_t>& mine, dist::Collective& ranks) {
  if (ranks.solo()) return mine;
  const std::vector<std::string> parts = ranks.gather(to_string(mine));
  if (parts.empty()) return {};
  StateWriter out;
  out.write<int64_t>(-static_cast<int64_t>(parts.size()));
  for (const std::string& part : parts) out.write_vector(to_bytes(part));
  return out.data();
}

std::vector<uint8_t> env_state_for_rank(const std::vector<uint8_t>& checkpoint,
                                        dist::Collective& ranks, const std::string& source) {
  int64_t first = 0;  // a VectorEnv state starts with its (positive) number of environments
  if (checkpoint.size() >= sizeof(first)) std::memcpy(&first, checkpoint.data(), sizeof(first));
  const int64_t written_by = first < 0 ? -first : 1;
  if (written_by != ranks.size())
    throw UsageError(fmt::format(
        "'{}' was written by a run of {} MPI rank{}; resume it with {} ({} now)", source,
        written_by, written_by == 1 ? "" : "s",
        written_by == 1 ? std::string("one process (no mpirun)")
                        : fmt::format("mpirun -np {}", written_by),
        ranks.size()));
  if (ranks.solo()) return checkpoint;
  StateReader in(checkpoint);
  in.read<int64_t>();
  std::vector<uint8_t> part;
  for (int r = 0; r <= ranks.rank(); ++r) part = in.read_vector<uint8_t>();
  return part;
}

void check_ranks_agree(uint64_t checksum, dist::Collective& ranks, int64_t update) {
  if (ranks.solo()) return;
  const std::string mine(reinterpret_cast<const char*>(&checksum), sizeof(checksum));
  const std::vector<std::string> all = ranks.gather(mine);
  std::string verdict = "same";
  for (size_t r = 1; r < all.size(); ++r)
    if (all[r] != all[0]) {
      verdict = fmt::format("after update {}, rank {}'s learner (parameters, optimiser state or "
                            "random stream) differs from rank 0's",
                            update, r);
      break;
    }
  verdict = ranks.broadcast(verdict);  // every rank stops, not only rank 0
  if (verdict != "same") throw std::runtime_error("data-parallel ranks disagree: " + verdict);
}

int64_t check_ranks_every() {
  if (const char* value = std::getenv("GAMMARL_CHECK_RANKS_EVERY"); value && *value)
    return std::max<int64_t>(0, std::atoll(value));
#ifdef NDEBUG
  return 0;
#else
  return 1;
#endif
}

}  // namespace gammarl::train
