// CPU time of the calling thread (s): what a run or a benchmark charges to one simulation,
// unaffected by other threads of the process and by waiting.
#pragma once

#include <time.h>

namespace flexmbd {

inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace flexmbd
