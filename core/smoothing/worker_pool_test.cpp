#include "smoothing/worker_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace tetmesh {
namespace {

TEST(WorkerPool, EveryItemRunsOnceInFixedChunksOverManyLoops) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.size(), 3);
  for (size_t count : {0, 1, 2, 5, 64, 1000}) {
    for (int threads : {1, 2, 3, 8}) {
      std::vector<int> hits(count, 0), worker_of(count, -1);
      pool.run(count, threads, [&](size_t begin, size_t end, int worker) {
        for (size_t i = begin; i < end; ++i) {
          ++hits[i];
          worker_of[i] = worker;
        }
      });
      for (size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i], 1) << count << " " << threads;
      // Contiguous chunks in worker order: the partition depends on the count alone.
      for (size_t i = 1; i < count; ++i) EXPECT_LE(worker_of[i - 1], worker_of[i]);
      if (count >= 2 && threads == 1) {
        EXPECT_EQ(worker_of[count - 1], 0);
      }
    }
  }
}

TEST(WorkerPool, ManyShortLoopsInARow) {
  // The smoother runs one loop per colour per sweep: thousands of short ones.
  WorkerPool pool(2);
  std::vector<int64_t> sums(2000, 0);
  for (size_t loop = 0; loop < sums.size(); ++loop) {
    std::vector<int64_t> part(2, 0);
    pool.run(100 + loop % 7, 2, [&](size_t begin, size_t end, int worker) {
      for (size_t i = begin; i < end; ++i)
        part[static_cast<size_t>(worker)] += static_cast<int64_t>(i);
    });
    sums[loop] = part[0] + part[1];
  }
  for (size_t loop = 0; loop < sums.size(); ++loop) {
    const int64_t n = static_cast<int64_t>(100 + loop % 7);
    EXPECT_EQ(sums[loop], n * (n - 1) / 2);
  }
}

TEST(WorkerPool, WorkersAsleepAfterALongSerialGapStillRunTheirChunks) {
  // The workers poll only briefly (tens of microseconds) before they block: a serial phase
  // longer than that (a topology batch's flips) must find them asleep and wake them.
  WorkerPool pool(2);
  for (int loop = 0; loop < 20; ++loop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(loop % 3 == 0 ? 3 : 0));
    std::vector<int> worker_of(64, -1);
    pool.run(worker_of.size(), 2, [&](size_t begin, size_t end, int worker) {
      for (size_t i = begin; i < end; ++i) worker_of[i] = worker;
    });
    // Fixed chunks: the second half is always the worker's, asleep or not.
    EXPECT_EQ(worker_of.front(), 0);
    EXPECT_EQ(worker_of.back(), 1) << loop;
  }
}

TEST(WorkerPool, ExceptionOfAChunkReachesTheCallerAndThePoolStaysUsable) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run(10, 2,
                        [](size_t begin, size_t, int) {
                          if (begin > 0) throw std::runtime_error("chunk failed");
                        }),
               std::runtime_error);
  int total = 0;
  std::vector<int> part(2, 0);
  pool.run(10, 2, [&](size_t begin, size_t end, int worker) {
    part[static_cast<size_t>(worker)] = static_cast<int>(end - begin);
  });
  total = part[0] + part[1];
  EXPECT_EQ(total, 10);
}

TEST(WorkerPool, SharedLoopRunsEveryItemOnceWithinItsGrains) {
  WorkerPool pool(3);
  for (size_t count : {0, 1, 2, 7, 64, 1001}) {
    for (int threads : {1, 2, 3}) {
      for (size_t grain : {1, 4, 100}) {
        std::vector<int> hits(count, 0);
        std::vector<int> worker_of(count, -1);
        pool.run_shared(count, threads, grain, [&](size_t begin, size_t end, int worker) {
          // One thread runs the whole range at once; more take it a grain at a time.
          if (threads > 1 && count >= 2) {
            EXPECT_LE(end - begin, grain);
          }
          for (size_t i = begin; i < end; ++i) {
            ++hits[i];
            worker_of[i] = worker;
          }
        });
        for (size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i], 1) << count << " " << threads;
        for (size_t i = 0; i < count; ++i) EXPECT_LT(worker_of[i], threads);
      }
    }
  }
}

TEST(WorkerPool, SharedLoopStartsEachThreadOnItsOwnPartAndStealsFromTheFarEnd) {
  // Items 0-31 are the caller's part, 32-63 the worker's. The caller holds its first item
  // until the worker, done with its own part, has taken every other item of the caller's
  // (a bound on the wait, so a broken pool fails instead of hanging). Should the worker
  // be first to item 0 too (the caller slow to start), the order is the same.
  WorkerPool pool(2);
  constexpr size_t kCount = 64;
  std::vector<size_t> worker_order;  // written by worker 1 only
  std::atomic<int> stolen{0};
  pool.run_shared(kCount, 2, 1, [&](size_t begin, size_t end, int worker) {
    ASSERT_EQ(end, begin + 1);
    if (worker == 1) {
      worker_order.push_back(begin);
      if (begin < kCount / 2) stolen.fetch_add(1);
    }
    if (begin == 0 && worker == 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (stolen.load() < static_cast<int>(kCount / 2 - 1) &&
             std::chrono::steady_clock::now() < deadline)
        std::this_thread::yield();
    }
  });
  std::vector<size_t> expected;
  for (size_t i = kCount / 2; i < kCount; ++i) expected.push_back(i);  // its own, front first
  for (size_t i = kCount / 2 - 1; i >= 1; --i)
    expected.push_back(i);  // the caller's, from the back
  if (worker_order.size() == kCount) expected.push_back(0);
  EXPECT_EQ(worker_order, expected);
}

TEST(WorkerPool, ExceptionOfASharedLoopReachesTheCaller) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run_shared(100, 2, 4,
                               [](size_t begin, size_t, int) {
                                 if (begin == 40) throw std::runtime_error("grain failed");
                               }),
               std::runtime_error);
  std::vector<int> hits(50, 0);
  pool.run_shared(50, 2, 3, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) ++hits[i];
  });
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(WorkerPool, SingleThreadPoolRunsOnTheCaller) {
  WorkerPool pool(1);
  EXPECT_EQ(pool.size(), 1);
  int calls = 0;
  pool.run(5, 4, [&](size_t begin, size_t end, int worker) {
    ++calls;
    EXPECT_EQ(begin, 0u);
    EXPECT_EQ(end, 5u);
    EXPECT_EQ(worker, 0);
  });
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace tetmesh
