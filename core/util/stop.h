// Stopping long computations from outside: a run's cancel flag, its wall-clock and CPU limits
// and the process's shutdown (a server stopping), seen by the thread doing the work. Work
// that can take long (compiling, mode computation, Newton iterations of a static solve or of
// the initial conditions, sub-steps of an adaptive step) calls checkStop(), which throws
// Stopped; the facade (Simulation::run) catches it and ends the run with its reason.
// A check costs two atomic loads without limits, and a steady-clock read with them.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace flexmbd {

// Limits of one run, s; 0 = none.
struct StopLimits {
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

enum class StopReason { none, cancelled, wall_limit, cpu_limit, shutdown };

// Thrown by checkStop(); what() says why ("the run reached its CPU limit of 60 s").
class Stopped : public std::runtime_error {
 public:
  Stopped(StopReason reason, const std::string& what) : std::runtime_error(what), reason(reason) {}
  StopReason reason;
};

// While alive, this thread's checks see `cancel` (may be null) and `limits`, counted from
// the scope's construction. Scopes nest: the innermost one is checked (shutdown always is).
class StopScope {
 public:
  explicit StopScope(const std::atomic<bool>* cancel, StopLimits limits = {});
  ~StopScope();
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;

  StopReason check();  // the reason to stop now, or none
  std::string describe(StopReason reason) const;

 private:
  const std::atomic<bool>* cancel_;
  StopLimits limits_;
  double wall0_ = 0.0, cpu0_ = 0.0;
  double next_cpu_check_ = 0.0;  // wall time (s since wall0_) before which the CPU limit cannot be reached
  StopScope* outer_;
};

// The reason the calling thread should stop, or none (no scope and no shutdown: none).
StopReason stopRequested();
// Throws Stopped when stopRequested() is not none.
void checkStop();

// Process-wide: every check in every thread reports shutdown from now on (serve's SIGTERM).
void requestShutdown();
bool shutdownRequested();

}  // namespace flexmbd
