#include "gammarl/nn/kernels.hpp"

#include <Eigen/Core>
#include <algorithm>

extern "C" {
// From libblas.so.3 (OpenBLAS here; every Debian BLAS provides the CBLAS interface).
void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha,
                 const float* a, int lda, const float* b, int ldb, float beta, float* c, int ldc);
}

namespace gammarl::nn {
namespace {
constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;
thread_local int64_t g_gemm_flops = 0;
using RowArray = Eigen::Array<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Plain loops the compiler vectorises; a clone per instruction set (AVX2 + FMA, AVX-512) is
// picked at load time, so the library stays portable and still uses the wide registers of the
// machine it runs on.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define GAMMARL_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define GAMMARL_VECTOR_CLONES
#endif

GAMMARL_VECTOR_CLONES
void add_bias_relu(float* __restrict y, const float* __restrict bias, int64_t rows, int64_t cols) {
  for (int64_t r = 0; r < rows; ++r, y += cols)
    for (int64_t c = 0; c < cols; ++c) y[c] = std::max(y[c] + bias[c], 0.0f);
}
GAMMARL_VECTOR_CLONES
void add_bias_plain(float* __restrict y, const float* __restrict bias, int64_t rows, int64_t cols) {
  for (int64_t r = 0; r < rows; ++r, y += cols)
    for (int64_t c = 0; c < cols; ++c) y[c] += bias[c];
}
GAMMARL_VECTOR_CLONES
void mask_and_sum_relu(float* __restrict delta, const float* __restrict a, int64_t rows,
                       int64_t cols, float* __restrict sum) {
  for (int64_t c = 0; c < cols; ++c) sum[c] = 0.0f;
  for (int64_t r = 0; r < rows; ++r, delta += cols, a += cols)
    for (int64_t c = 0; c < cols; ++c) {
      delta[c] = a[c] > 0.0f ? delta[c] : 0.0f;
      sum[c] += delta[c];
    }
}
GAMMARL_VECTOR_CLONES
void mask_and_sum_tanh(float* __restrict delta, const float* __restrict a, int64_t rows,
                       int64_t cols, float* __restrict sum) {
  for (int64_t c = 0; c < cols; ++c) sum[c] = 0.0f;
  for (int64_t r = 0; r < rows; ++r, delta += cols, a += cols)
    for (int64_t c = 0; c < cols; ++c) {
      delta[c] *= 1.0f - a[c] * a[c];  // tanh' from the activation itself
      sum[c] += delta[c];
    }
}
GAMMARL_VECTOR_CLONES
void column_sums_impl(const float* __restrict x, int64_t rows, int64_t cols,
                      float* __restrict sum) {
  for (int64_t c = 0; c < cols; ++c) sum[c] = 0.0f;
  for (int64_t r = 0; r < rows; ++r, x += cols)
    for (int64_t c = 0; c < cols; ++c) sum[c] += x[c];
}
GAMMARL_VECTOR_CLONES
void relu_in_place(float* __restrict y, int64_t n) {
  for (int64_t i = 0; i < n; ++i) y[i] = std::max(y[i], 0.0f);
}
GAMMARL_VECTOR_CLONES
void mask_relu(float* __restrict delta, const float* __restrict a, int64_t n) {
  for (int64_t i = 0; i < n; ++i) delta[i] = a[i] > 0.0f ? delta[i] : 0.0f;
}
GAMMARL_VECTOR_CLONES
void mask_tanh(float* __restrict delta, const float* __restrict a, int64_t n) {
  for (int64_t i = 0; i < n; ++i) delta[i] *= 1.0f - a[i] * a[i];
}
}  // namespace

int64_t gemm_flops_issued() { return g_gemm_flops; }
void count_product_flops(int64_t flops) { g_gemm_flops += flops; }

void gemm_abt(const float* a, const float* b, float* c, int64_t m, int64_t n, int64_t k) {
  g_gemm_flops += 2 * m * n * k;
  cblas_sgemm(kRowMajor, kNoTrans, kTrans, static_cast<int>(m), static_cast<int>(n),
              static_cast<int>(k), 1.0f, a, static_cast<int>(k), b, static_cast<int>(k), 0.0f, c,
              static_cast<int>(n));
}

void gemm_atb(const float* a, const float* b, float* c, int64_t m, int64_t n, int64_t k) {
  g_gemm_flops += 2 * m * n * k;
  cblas_sgemm(kRowMajor, kTrans, kNoTrans, static_cast<int>(m), static_cast<int>(n),
              static_cast<int>(k), 1.0f, a, static_cast<int>(m), b, static_cast<int>(n), 0.0f, c,
              static_cast<int>(n));
}

void gemm_ab(const float* a, const float* b, float* c, int64_t m, int64_t n, int64_t k,
             int64_t ldb) {
  g_gemm_flops += 2 * m * n * k;
  cblas_sgemm(kRowMajor, kNoTrans, kNoTrans, static_cast<int>(m), static_cast<int>(n),
              static_cast<int>(k), 1.0f, a, static_cast<int>(k), b, static_cast<int>(ldb), 0.0f, c,
              static_cast<int>(n));
}

void add_bias(float* y, const float* bias, int64_t rows, int64_t cols) {
  add_bias_plain(y, bias, rows, cols);
}

void add_bias_activate(float* y, const float* bias, int64_t rows, int64_t cols,
                       Activation activation) {
  if (activation == Activation::relu) {
    add_bias_relu(y, bias, rows, cols);
    return;
  }
  // Eigen's vectorised tanh: the scalar libm tanhf was 60% of a PPO training step.
  Eigen::Map<RowArray> z(y, rows, cols);
  const Eigen::Map<const Eigen::Array<float, 1, Eigen::Dynamic>> b(bias, cols);
  z = (z.rowwise() + b).tanh();  // coefficient-wise: no temporary needed
}

void mask_and_sum(float* delta, const float* a, int64_t rows, int64_t cols, float* sum,
                  Activation activation) {
  if (activation == Activation::relu)
    mask_and_sum_relu(delta, a, rows, cols, sum);
  else
    mask_and_sum_tanh(delta, a, rows, cols, sum);
}

void activate(float* y, int64_t n, Activation activation) {
  if (activation == Activation::relu) {
    relu_in_place(y, n);
    return;
  }
  Eigen::Map<Eigen::ArrayXf> z(y, n);
  z = z.tanh();
}

void mask(float* delta, const float* a, int64_t n, Activation activation) {
  if (activation == Activation::relu)
    mask_relu(delta, a, n);
  else
    mask_tanh(delta, a, n);
}

void column_sums(const float* x, int64_t rows, int64_t cols, float* sum) {
  column_sums_impl(x, rows, cols, sum);
}

}  // namespace gammarl::nn
