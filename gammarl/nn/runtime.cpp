#include "gammarl/nn/runtime.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <malloc.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "gammarl/nn/kernels.hpp"

namespace gammarl::nn {
namespace {

// Runs `work`; should it not return within `deadline`, prints `message` and ends the process
// (exit 1). Neither LibTorch's pthreadpool nor OpenBLAS fails when the address-space limit
// (ulimit -v) leaves no room for a worker's stack or a buffer: the pool waits for workers
// that never started, and OpenBLAS retries its buffer allocation for ever. Without this a
// memory-limited Slurm job would hang until its time limit.
template <typename Work>
void within_deadline(std::chrono::seconds deadline, const std::string& message, Work&& work) {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::thread watchdog;
  try {
    watchdog = std::thread([&] {
      std::unique_lock lock(mutex);
      if (!cv.wait_for(lock, deadline, [&] { return done; })) {
        std::fputs(message.c_str(), stderr);
        std::fflush(stderr);
        _exit(1);
      }
    });
  } catch (const std::system_error& e) {
    throw std::runtime_error(fmt::format(
        "cannot start a thread ({}): the process's limits (ulimit -v, ulimit -u) leave no "
        "room for one; raise them",
        e.what()));
  }
  work();
  {
    std::lock_guard lock(mutex);
    done = true;
  }
  cv.notify_one();
  watchdog.join();
}

// Under an address-space limit neither pool reports a failure (see within_deadline), so
// what they will ask for is asked for here first, where a refusal can be reported at once:
// the 128 MiB buffer (BUFFER_SIZE of Debian's OpenBLAS 0.3 on x86-64, plus a page) that
// OpenBLAS takes at its first product, then `threads` workers' stacks. Both are given back
// at once. The buffer first: glibc keeps the freed chunk in its heap (M_TRIM_THRESHOLD), so
// OpenBLAS's malloc of the same size then gets it whatever the threads reserved meanwhile.
void check_room_for_pools(int64_t threads) {
  const std::string advice =
      "the process's address-space limit (ulimit -v) leaves too little room: raise it, or "
      "lower run.torch_threads";
  constexpr size_t kOpenBlasBuffer = (size_t{128} << 20) + 4096;
  void* buffer = std::malloc(kOpenBlasBuffer);
  if (buffer == nullptr)
    throw std::runtime_error(
        fmt::format("cannot reserve OpenBLAS's 128 MiB working buffer: {}", advice));
  std::free(buffer);
  std::vector<std::thread> workers;
  try {
    for (int64_t i = 0; i < threads; ++i) workers.emplace_back([] {});
  } catch (const std::system_error& e) {
    for (auto& w : workers) w.join();
    throw std::runtime_error(fmt::format("cannot start {} threads for LibTorch's pool ({}): {}",
                                         threads, e.what(), advice));
  }
  for (auto& w : workers) w.join();
}

std::string pools_deadline_message(int64_t threads) {
  return fmt::format(
      "gammarl: failed: LibTorch's and OpenBLAS's thread pools ({} threads) did not start "
      "within 20 s: the process's address-space limit (ulimit -v) leaves too little room for "
      "their stacks and buffers; raise it or lower run.torch_threads\n",
      threads);
}

std::mutex hook_mutex;
void (*torch_threads_hook)(int64_t) = nullptr;
int64_t configured_threads = 0;  // 0: configure_runtime has not been called

}  // namespace

void set_torch_threads_hook(void (*set_threads)(int64_t)) {
  std::lock_guard lock(hook_mutex);
  torch_threads_hook = set_threads;
  if (configured_threads > 0)
    within_deadline(std::chrono::seconds(20), pools_deadline_message(configured_threads),
                    [&] { set_threads(configured_threads); });
}

void configure_runtime(int64_t threads) {
  // LibTorch allocates and frees tensors of a few hundred KB at every minibatch; glibc
  // serves those with mmap and unmaps them on free, so each one paid page faults and
  // zeroing. Measured on Tetris PPO: 2.2k -> 14.5k steps/s (docs/benchmarks.md).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  check_room_for_pools(threads);
  std::lock_guard lock(hook_mutex);
  configured_threads = threads;
  within_deadline(
      std::chrono::seconds(20), pools_deadline_message(threads),
      [&] {
        if (torch_threads_hook != nullptr) torch_threads_hook(threads);
        // Looked up at run time: the symbol exists only when libblas.so.3 is OpenBLAS.
        using SetThreads = void (*)(int);
        if (auto set =
                reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
          set(static_cast<int>(threads));
        // A first product: OpenBLAS takes its buffer now, under the deadline, not at the
        // first minibatch.
        std::array<float, 4> a{1, 2, 3, 4}, c{};
        gemm_abt(a.data(), a.data(), c.data(), 2, 2, 2);
      });
}

}  // namespace gammarl::nn
