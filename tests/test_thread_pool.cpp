// ThreadPool: every shard runs once per job, results are visible to the caller afterwards
// (plain, non-atomic writes: ThreadSanitizer checks the ordering, docs/reliability.md),
// and a shard's exception reaches the caller without breaking the pool.
#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/thread_pool.hpp"

namespace ffr {
namespace {

TEST(ThreadPool, EveryShardRunsOncePerJobAndItsWritesAreSeen) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    ASSERT_EQ(pool.threads(), threads);
    std::vector<long> per_shard(threads, 0);
    long total = 0;
    for (int job = 0; job < 2000; ++job) {
      pool.run([&](int shard) { per_shard[shard] += job + shard; });
      // The caller reads the workers' plain writes right after run() returns.
      total += std::accumulate(per_shard.begin(), per_shard.end(), 0L);
      std::fill(per_shard.begin(), per_shard.end(), 0);
    }
    const long jobs = 2000;
    EXPECT_EQ(total, threads * jobs * (jobs - 1) / 2 + jobs * threads * (threads - 1) / 2) << threads << " threads";
  }
}

TEST(ThreadPool, TheCallerTakesShardZeroAndOneThreadRunsInline) {
  ThreadPool pool(2);
  std::vector<std::thread::id> ran(2);
  pool.run([&](int shard) { ran[shard] = std::this_thread::get_id(); });
  EXPECT_EQ(ran[0], std::this_thread::get_id());
  EXPECT_NE(ran[1], std::this_thread::get_id());
  ThreadPool inline_pool(1);
  std::thread::id only;
  inline_pool.run([&](int) { only = std::this_thread::get_id(); });
  EXPECT_EQ(only, std::this_thread::get_id());
}

TEST(ThreadPool, AShardsExceptionReachesTheCallerAndThePoolGoesOn) {
  ThreadPool pool(3);
  for (int failing : {0, 1, 2}) {
    EXPECT_THROW(pool.run([&](int shard) {
      if (shard == failing) throw std::runtime_error("shard failed");
    }), std::runtime_error) << "shard " << failing;
    std::vector<int> ran(3, 0);
    pool.run([&](int shard) { ran[shard] = 1; });
    EXPECT_EQ(ran, std::vector<int>({1, 1, 1}));
  }
}

TEST(ThreadPool, PoolsStartAndStopCleanly) {
  for (int k = 0; k < 200; ++k) {
    ThreadPool idle(2);
    ThreadPool used(2);
    int sum = 0;
    std::vector<int> parts(2, 0);
    used.run([&](int shard) { parts[shard] = shard + 1; });
    sum = parts[0] + parts[1];
    ASSERT_EQ(sum, 3);
  }
}

}  // namespace
}  // namespace ffr
