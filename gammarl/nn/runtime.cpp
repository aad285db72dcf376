#include "gammarl/nn/runtime.hpp"

#include <dlfcn.h>
#include <malloc.h>

namespace gammarl::nn {

void configure_runtime(int64_t threads) {
  torch::set_num_threads(static_cast<int>(threads));
  // Looked up at run time: the symbol exists only when libblas.so.3 is OpenBLAS.
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(static_cast<int>(threads));
  // LibTorch allocates and frees tensors of a few hundred KB at every minibatch; glibc
  // serves those with mmap and unmaps them on free, so each one paid page faults and
  // zeroing. Measured on Tetris PPO: 2.2k -> 14.5k steps/s (docs/benchmarks.md).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace gammarl::nn
