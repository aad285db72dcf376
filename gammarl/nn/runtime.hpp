#pragma once
// Process-wide settings for fast training on CPU; call once before training.
#include <cstdint>

namespace gammarl::nn {

// Sets OpenBLAS's pool and LibTorch's intra-op threads to `threads` (LibTorch's when it is
// loaded: see set_torch_threads_hook), and keeps glibc from returning freed minibatch
// tensors to the OS (see runtime.cpp: without it a fifth of PPO's time went to page faults).
void configure_runtime(int64_t threads);

// How LibTorch's thread count is set, given by its half when it is loaded
// (train/torch_backend): called at once with configure_runtime's count if that has been
// given, and by every later configure_runtime, under the same deadline as OpenBLAS's pool.
void set_torch_threads_hook(void (*set_threads)(int64_t));

}  // namespace gammarl::nn
