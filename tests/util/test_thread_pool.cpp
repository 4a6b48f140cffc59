// The run's thread pool (core/util/thread_pool.h): every piece of a loop runs exactly once,
// on any number of threads, and loops follow each other without a lost or repeated piece.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "util/thread_pool.h"

namespace flexmbd {
namespace {

TEST(ThreadPool, EveryIndexOnceForAnyThreadCountAndGrain) {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int n : {0, 1, 7, 64, 1000, 10007}) {
      for (int grain : {1, 3, 100}) {
        std::vector<int> hits(n, 0);
        parallelFor(&pool, n, grain, [&](int b, int e) {
          ASSERT_LE(0, b);
          ASSERT_LE(b, e);
          ASSERT_LE(e, n);
          for (int i = b; i < e; ++i) ++hits[i];
        });
        for (int i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << threads << " threads, n " << n << ", grain " << grain << ", index " << i;
      }
    }
  }
}

TEST(ThreadPool, ManyLoopsInARowAndASerialFallback) {
  // 2000 loops back to back (workers spinning and sleeping between them): every sum is right.
  ThreadPool pool(2);
  std::vector<double> x(4096);
  for (int k = 0; k < 2000; ++k) {
    parallelFor(&pool, static_cast<int>(x.size()), 64, [&](int b, int e) {
      for (int i = b; i < e; ++i) x[i] = k + i;
    });
    double s = 0;
    for (double xi : x) s += xi;
    ASSERT_DOUBLE_EQ(s, 4096.0 * k + 4095.0 * 4096.0 / 2) << "loop " << k;
  }
  // No pool, or too few items for two pieces: one call on this thread.
  int calls = 0;
  parallelFor(nullptr, 100, 10, [&](int b, int e) { ++calls; EXPECT_EQ(b, 0); EXPECT_EQ(e, 100); });
  parallelFor(&pool, 15, 10, [&](int b, int e) { ++calls; EXPECT_EQ(b, 0); EXPECT_EQ(e, 15); });
  EXPECT_EQ(calls, 2);
}

TEST(ThreadPool, WorkersCpuTimeIsCounted) {
  ThreadPool pool(2);
  const double before = pool.workerCpuSeconds();
  std::vector<double> x(1 << 16, 1.0);
  for (int k = 0; k < 200; ++k)
    parallelFor(&pool, static_cast<int>(x.size()), 256, [&](int b, int e) {
      for (int i = b; i < e; ++i) x[i] = std::sqrt(x[i] + k);
    });
  EXPECT_GT(pool.workerCpuSeconds(), before);
  EXPECT_EQ(ThreadPool(1).workerCpuSeconds(), 0.0);
}

}  // namespace
}  // namespace flexmbd
