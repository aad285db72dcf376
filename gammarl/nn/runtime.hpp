#pragma once
// Process-wide settings for fast LibTorch training on CPU; call once before training.
#include <cstdint>

namespace gammarl::nn {

// Sets LibTorch's intra-op threads and OpenBLAS's own pool to `threads`, and keeps
// glibc from returning freed minibatch tensors to the OS (see runtime.cpp: without it a
// fifth of PPO's time went to page faults).
void configure_runtime(int64_t threads);

}  // namespace gammarl::nn
