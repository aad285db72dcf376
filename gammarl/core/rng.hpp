#pragma once
// Random numbers for environments: small state, fast, reproducible from a 64-bit seed.
//
// Why not std::mt19937_64: its 2.5 KB state per environment and slow seeding matter when
// thousands of environments are reset; its distributions are also not specified
// bit-for-bit across standard libraries, and we want the same game on every machine.
// xoshiro256** (Blackman & Vigna) with splitmix64 seeding is the usual choice.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace gammarl {

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  // Resets the stream: equal seeds give equal streams.
  void reseed(uint64_t seed) {
    for (auto& word : state_) word = splitmix64(seed);
    has_spare_normal_ = false;
  }

  uint64_t next_u64() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-32 for small n).
  uint32_t uniform_int(uint32_t n) {
    return static_cast<uint32_t>(((next_u64() >> 32) * static_cast<uint64_t>(n)) >> 32);
  }

  // Uniform double in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Skips n draws: where the others' draws of a shared stream go (data-parallel PPO's ranks
  // each sample their own environments' actions from the one stream of the whole run).
  void discard(uint64_t n) {
    for (uint64_t i = 0; i < n; ++i) next_u64();
  }

  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // Standard normal (Box-Muller; the second value is kept for the next call).
  double normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_normal_ = radius * std::sin(angle);
    has_spare_normal_ = true;
    return radius * std::cos(angle);
  }

  // The whole state, for checkpoints. A spare normal is dropped on restore: callers that
  // checkpoint mid-stream should do so between whole draws (environments do).
  const State& state() const { return state_; }
  void set_state(const State& state) {
    state_ = state;
    has_spare_normal_ = false;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  State state_{};
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace gammarl
