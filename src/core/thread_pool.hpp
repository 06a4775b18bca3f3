#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ffr {

/// A fixed pool that runs fn(shard) for shards 0..threads-1 and waits for all of them.
/// The caller's thread takes shard 0, so a pool of one thread runs inline. Jobs come
/// every few hundred microseconds in a training loop, so waiting threads spin briefly
/// before they sleep: a sleeping thread takes tens of microseconds to wake on a VM.
class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Runs fn(shard) on every shard; returns when all are done, rethrowing the first
  /// exception a shard threw. Not reentrant.
  void run(const std::function<void(int)>& fn);

 private:
  void work(int shard);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  const std::function<void(int)>* job_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;
};

}  // namespace ffr
