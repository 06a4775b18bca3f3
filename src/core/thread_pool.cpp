#include "core/thread_pool.hpp"

namespace ffr {
namespace {

/// Spins for a while on `done()`, yielding; true if it became true.
template <class Done>
bool spin_until(Done done) {
  for (int k = 0; k < 20000; ++k) {
    if (done()) return true;
    if (k > 200) std::this_thread::yield();
  }
  return done();
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  for (int shard = 1; shard < threads; ++shard) workers_.emplace_back([this, shard] { work(shard); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_.store(true);
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::run(const std::function<void(int)>& fn) {
  if (workers_.empty()) {
    fn(0);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &fn;
    pending_.store(static_cast<int>(workers_.size()));
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_.notify_all();
  std::exception_ptr own_error;
  try {
    fn(0);
  } catch (...) {
    own_error = std::current_exception();
  }
  if (!spin_until([this] { return pending_.load(std::memory_order_acquire) == 0; })) {
    while (pending_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
  }
  std::lock_guard lock(mutex_);
  job_ = nullptr;
  std::exception_ptr error = own_error ? own_error : error_;
  error_ = nullptr;
  if (error) std::rethrow_exception(error);
}

void ThreadPool::work(int shard) {
  std::uint64_t seen = 0;
  for (;;) {
    const auto ready = [&] { return stop_.load() || generation_.load(std::memory_order_acquire) != seen; };
    if (!spin_until(ready)) {
      std::unique_lock lock(mutex_);
      start_.wait(lock, ready);
    }
    if (stop_.load()) return;
    const std::function<void(int)>* job;
    {
      std::lock_guard lock(mutex_);
      seen = generation_.load();
      job = job_;
    }
    std::exception_ptr error;
    try {
      (*job)(shard);
    } catch (...) {
      error = std::current_exception();
    }
    if (error) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = error;
    }
    pending_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

}  // namespace ffr
