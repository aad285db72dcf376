#pragma once
// The arithmetic the hand-written layers (nn/dense, nn/conv) are made of: row-major products
// through cblas_sgemm, and the fused element-wise passes around them (bias + activation;
// activation derivative + bias gradient). One place, so every fast path shares the same
// vectorised loops and the same FLOP counter.
#include <cstdint>

namespace gammarl::nn {

enum class Activation { tanh, relu };

// Floating-point operations of the products this thread has issued so far (2mnk each, for
// these GEMMs and for nn/conv's convolutions): benchmarks give learner speeds as fractions of
// the GEMM floor with it.
int64_t gemm_flops_issued();
void count_product_flops(int64_t flops);

// c (m x n) = a (m x k) * b^T, b given as (n x k).
void gemm_abt(const float* a, const float* b, float* c, int64_t m, int64_t n, int64_t k);
// c (m x n) = a^T * b, a given as (k x m), b as (k x n).
void gemm_atb(const float* a, const float* b, float* c, int64_t m, int64_t n, int64_t k);
// c (m x n) = a (m x k) * b (k x n), b's rows ldb apart (>= n: a block of columns of a wider b).
void gemm_ab(const float* a, const float* b, float* c, int64_t m, int64_t n, int64_t k,
             int64_t ldb);

// y (rows x cols) += bias row by row.
void add_bias(float* y, const float* bias, int64_t rows, int64_t cols);
// y = activation(y + bias), in one pass.
void add_bias_activate(float* y, const float* bias, int64_t rows, int64_t cols,
                       Activation activation);
// delta (rows x cols) *= activation'(from its output a), and sum[c] = the column sums of the
// result: the derivative and the bias gradient of the layer below in one pass.
void mask_and_sum(float* delta, const float* a, int64_t rows, int64_t cols, float* sum,
                  Activation activation);
// y (n) = activation(y), in place.
void activate(float* y, int64_t n, Activation activation);
// delta (n) *= activation'(from its output a).
void mask(float* delta, const float* a, int64_t n, Activation activation);
// sum[c] = sum over rows of x (rows x cols).
void column_sums(const float* x, int64_t rows, int64_t cols, float* sum);

}  // namespace gammarl::nn
