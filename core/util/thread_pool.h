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

  // Runs fn(ctx, c) for every chunk c in [0, chunks) (chunks < 65536) on the pool's threads,
  // the caller's included, and returns when all are done. Not reentrant: one loop at a time,
  // from one thread.
  void run(int chunks, void (*fn)(void*, int), void* ctx);

  // CPU time of the workers so far (s; the caller's own is its thread's).
  double workerCpuSeconds();

  // The machine's hardware threads (at least 1).
  static int hardwareThreads();

 private:
  void work();
  // Takes and runs chunks of the loop published as `state` while any are left.
  void drain(unsigned long long state);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_cv_;
  // The current loop: its function and context (read only by a thread that has claimed one
  // of its chunks), and its state: generation (bits 32-63), chunk count (16-31) and next
  // chunk (0-15), one word, so that a chunk is claimed by one compare-exchange that fails for
  // a loop already over. A late worker therefore never runs a chunk of a finished loop, and
  // the caller, which takes chunks too, never waits for a worker that has not started.
  void (*fn_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  std::atomic<unsigned long long> state_{0};
  std::atomic<int> done_{0};  // chunks of the current loop finished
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
  const int pieces = std::min({n / grain, 4 * pool->size(), 60000});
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
