#pragma once
// The GEMM floor every learner benchmark is measured against, in the same process: the rate
// (FLOP per CPU-second, one core) of OpenBLAS's sgemm on a given shape, row-major A (m x k)
// times B^T (B given as n x k), as the dense layers' forward products issue it.
#include <cstdint>

namespace gammarl::bench {

// Measured once per shape per process (about 0.3 s of CPU time), then cached.
double sgemm_flops_per_cpu_second(int64_t m, int64_t n, int64_t k);

// CPU seconds this process has used.
double process_cpu_seconds();

}  // namespace gammarl::bench
