#pragma once
// A fixed pool for data-parallel loops over environments.
//
// parallel_for(n, fn) splits [0, n) into one contiguous chunk per thread, the calling
// thread taking the first, and returns when all chunks are done. Workers spin briefly
// before sleeping (std::atomic::wait, a futex on Linux): a vector-env step is a few
// microseconds, shorter than a sleep/wake round trip.
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gammarl {

class ThreadPool {
 public:
  // `threads` counts the caller: 1 runs everything inline, with no worker thread.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(begin, end) on each chunk. An exception thrown by any chunk is rethrown here
  // (the first one, if several throw).
  void parallel_for(int64_t n, const std::function<void(int64_t, int64_t)>& fn);

 private:
  void worker_loop(int index);
  void run_chunk(int index) noexcept;

  std::vector<std::thread> workers_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stopping_{false};
  const std::function<void(int64_t, int64_t)>* job_ = nullptr;
  int64_t job_size_ = 0;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace gammarl
