#include "gemm_floor.hpp"

#include <benchmark/benchmark.h>

#include <ctime>
#include <map>
#include <tuple>
#include <vector>

#include "gammarl/core/build_info.hpp"
#include "gammarl/nn/blas.hpp"

extern "C" void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha,
                            const float* a, int lda, const float* b, int ldb, float beta, float* c,
                            int ldc);

namespace gammarl::bench {
namespace {
constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;

void product(const std::vector<float>& a, const std::vector<float>& b, std::vector<float>& c,
             int64_t m, int64_t n, int64_t k) {
  cblas_sgemm(kRowMajor, kNoTrans, kTrans, static_cast<int>(m), static_cast<int>(n),
              static_cast<int>(k), 1.0f, a.data(), static_cast<int>(k), b.data(),
              static_cast<int>(k), 0.0f, c.data(), static_cast<int>(n));
}
}  // namespace

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double sgemm_flops_per_cpu_second(int64_t m, int64_t n, int64_t k) {
  static std::map<std::tuple<int64_t, int64_t, int64_t>, double> cache;
  const auto key = std::make_tuple(m, n, k);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  std::vector<float> a(static_cast<size_t>(m * k), 0.5f), b(static_cast<size_t>(n * k), 0.25f),
      c(static_cast<size_t>(m * n));
  for (int i = 0; i < 3; ++i) product(a, b, c, m, n, k);  // warm up
  int64_t count = 0;
  const double start = process_cpu_seconds();
  double elapsed = 0;
  do {
    for (int i = 0; i < 8; ++i) product(a, b, c, m, n, k);
    count += 8;
    elapsed = process_cpu_seconds() - start;
  } while (elapsed < 0.3);
  benchmark::DoNotOptimize(c.data());
  return cache[key] = 2.0 * static_cast<double>(m * n * k) * static_cast<double>(count) / elapsed;
}

// The reference products themselves, as benchmarks of their own (GFLOP/s per CPU-second).
void BM_Sgemm(benchmark::State& state) {
  const int64_t m = state.range(0), n = state.range(1), k = state.range(2);
  std::vector<float> a(static_cast<size_t>(m * k), 0.5f), b(static_cast<size_t>(n * k), 0.25f),
      c(static_cast<size_t>(m * n));
  for (auto _ : state) {
    product(a, b, c, m, n, k);
    benchmark::DoNotOptimize(c.data());
  }
  state.SetLabel("OpenBLAS " + gammarl::openblas_kernel());
  state.counters["GFLOP_per_s"] = benchmark::Counter(
      2e-9 * static_cast<double>(m * n * k) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
// 256^3 (the floor), the 64-wide hidden layer of the sweeps' SAC (batch 256), the 256-wide
// one, and a first layer on the reach observation + action (15 + 6).
BENCHMARK(BM_Sgemm)->Args({256, 256, 256})->Args({256, 64, 64})->Args({256, 256, 21})
    ->Args({256, 64, 21});

}  // namespace gammarl::bench
