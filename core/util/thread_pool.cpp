#include "util/thread_pool.h"

#include <pthread.h>
#include <time.h>

namespace flexmbd {

namespace {
// Spins (yielding) before a thread sleeps: a step's loops follow each other within tens of
// microseconds, and waking a sleeping thread costs about as much.
constexpr int kSpin = 4000;
}  // namespace

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

int ThreadPool::hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

double ThreadPool::workerCpuSeconds() {
  double s = 0.0;
  for (std::thread& t : workers_) {
    clockid_t id;
    timespec ts{};
    if (pthread_getcpuclockid(t.native_handle(), &id) == 0 && clock_gettime(id, &ts) == 0)
      s += static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return s;
}

namespace {
constexpr unsigned long long kIndexMask = 0xffffull;
unsigned long long generationOf(unsigned long long s) { return s >> 32; }
int chunksOf(unsigned long long s) { return static_cast<int>((s >> 16) & kIndexMask); }
int nextOf(unsigned long long s) { return static_cast<int>(s & kIndexMask); }
}  // namespace

void ThreadPool::run(int chunks, void (*fn)(void*, int), void* ctx) {
  if (workers_.empty() || chunks <= 1) {
    for (int c = 0; c < chunks; ++c) fn(ctx, c);
    return;
  }
  const unsigned long long next_generation = generationOf(state_.load(std::memory_order_relaxed)) + 1;
  const unsigned long long published =
      (next_generation << 32) | (static_cast<unsigned long long>(chunks) << 16);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = fn;
    ctx_ = ctx;
    done_.store(0, std::memory_order_relaxed);
    state_.store(published, std::memory_order_release);
  }
  wake_.notify_all();
  drain(published);
  for (int i = 0; i < kSpin && done_.load(std::memory_order_acquire) != chunks; ++i)
    std::this_thread::yield();
  if (done_.load(std::memory_order_acquire) != chunks) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return done_.load(std::memory_order_acquire) == chunks; });
  }
}

void ThreadPool::drain(unsigned long long s) {
  const int chunks = chunksOf(s);
  for (;;) {
    if (nextOf(s) >= chunks) return;
    // Claim chunk nextOf(s) of this loop; fails (and reloads s) if another thread took it or
    // the loop is over (a new generation).
    const unsigned long long claimed = s;
    if (!state_.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
      if (generationOf(s) != generationOf(claimed)) return;
      continue;
    }
    fn_(ctx_, nextOf(claimed));
    s = claimed + 1;
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == chunks) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      done_cv_.notify_one();
    }
  }
}

void ThreadPool::work() {
  unsigned long long seen = 0;
  for (;;) {
    unsigned long long s = state_.load(std::memory_order_acquire);
    for (int i = 0; i < kSpin && generationOf(s) == seen; ++i) {
      std::this_thread::yield();
      s = state_.load(std::memory_order_acquire);
    }
    if (generationOf(s) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] {
        s = state_.load(std::memory_order_acquire);
        return stop_ || generationOf(s) != seen;
      });
      if (stop_) return;
    }
    seen = generationOf(s);
    drain(s);
  }
}

}  // namespace flexmbd
