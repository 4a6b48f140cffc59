#include "util/stop.h"

#include <chrono>
#include <sstream>

#include "util/cpu_clock.h"

namespace flexmbd {

namespace {

std::atomic<bool> g_shutdown{false};
thread_local StopScope* t_scope = nullptr;

double wallSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string seconds(double s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

}  // namespace

StopScope::StopScope(const std::atomic<bool>* cancel, StopLimits limits)
    : cancel_(cancel), limits_(limits), outer_(t_scope) {
  if (limits_.wall_s > 0 || limits_.cpu_s > 0) {
    wall0_ = wallSeconds();
    cpu0_ = threadCpuSeconds();
    next_cpu_check_ = limits_.cpu_s;
  }
  t_scope = this;
}

StopScope::~StopScope() { t_scope = outer_; }

StopReason StopScope::check() {
  if (g_shutdown.load(std::memory_order_relaxed)) return StopReason::shutdown;
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) return StopReason::cancelled;
  if (limits_.wall_s <= 0 && limits_.cpu_s <= 0) return StopReason::none;
  const double wall = wallSeconds() - wall0_;
  if (limits_.wall_s > 0 && wall >= limits_.wall_s) return StopReason::wall_limit;
  // A thread's CPU time grows at most as fast as the wall clock: the limit cannot be reached
  // before wall0_ + the CPU time left, so the (slower) CPU clock is read only then.
  if (limits_.cpu_s > 0 && wall >= next_cpu_check_) {
    const double left = limits_.cpu_s - (threadCpuSeconds() - cpu0_);
    if (left <= 0) return StopReason::cpu_limit;
    next_cpu_check_ = wall + left;
  }
  return StopReason::none;
}

std::string StopScope::describe(StopReason reason) const {
  switch (reason) {
    case StopReason::none: return "";
    case StopReason::cancelled: return "cancelled";
    case StopReason::wall_limit:
      return "the run reached its wall-clock limit of " + seconds(limits_.wall_s) + " s";
    case StopReason::cpu_limit:
      return "the run reached its CPU-time limit of " + seconds(limits_.cpu_s) + " s";
    case StopReason::shutdown: return "the server is stopping";
  }
  return "";
}

StopReason stopRequested() {
  if (t_scope) return t_scope->check();
  return g_shutdown.load(std::memory_order_relaxed) ? StopReason::shutdown : StopReason::none;
}

void checkStop() {
  const StopReason r = stopRequested();
  if (r == StopReason::none) return;
  throw Stopped(r, t_scope ? t_scope->describe(r) : "the server is stopping");
}

void requestShutdown() { g_shutdown = true; }
bool shutdownRequested() { return g_shutdown.load(); }

}  // namespace flexmbd
