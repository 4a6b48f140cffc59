// A fixed set of worker threads for the loops of one run (element forces and tangents). The
// caller's thread works too: a pool of T threads starts T - 1 workers, once. A loop is split in
// chunks that the threads take in turn; every chunk writes only its own outputs, and the
// caller sums them afterwards in a fixed order, so that results do not depend on the number of
// threads (docs/design.md, "Threads"). Nothing allocates after construction; workers spin
// briefly for the next loop and then sleep, so an idle pool costs no CPU.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace flexmbd {

class ThreadPool {
 public:
  // threads >= 1 (1: no workers, every loop runs on the caller's thread).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs fn(ctx, c) for every chunk c in [0, chunks) on the pool's threads and returns when all
  // are done. Not reentrant: one loop at a time, from one thread.
  void run(int chunks, void (*fn)(void*, int), void* ctx);

  // CPU time of the workers so far (s; the caller's own is its thread's).
  double workerCpuSeconds();

  // The machine's hardware threads (at least 1).
  static int hardwareThreads();

 private:
  void work();
  void drain();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // The current loop.
  void (*fn_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  int chunks_ = 0;
  std::atomic<int> next_{0};  // the next chunk to take
  std::atomic<int> busy_{0};  // workers not done with the current loop
  std::atomic<long> generation_{0};
  bool stop_ = false;
};

// f(begin, end) over [0, n) in pieces, on the pool when it has more than one thread and n is at
// least 2 * grain (each piece then has at least grain items); otherwise f(0, n) here.
template <class F>
void parallelFor(ThreadPool* pool, int n, int grain, F&& f) {
  if (!pool || pool->size() < 2 || n < 2 * grain) {
    if (n > 0) f(0, n);
    return;
  }
  // A few pieces per thread, so that a thread slowed by the machine does not hold the others.
  const int pieces = std::min(n / grain, 4 * pool->size());
  struct Loop {
    F* f;
    int n, pieces;
  } loop{&f, n, pieces};
  pool->run(
      pieces,
      [](void* ctx, int c) {
        const Loop& l = *static_cast<Loop*>(ctx);
        const long b = static_cast<long>(l.n) * c / l.pieces, e = static_cast<long>(l.n) * (c + 1) / l.pieces;
        (*l.f)(static_cast<int>(b), static_cast<int>(e));
      },
      &loop);
}

}  // namespace flexmbd
