// Scratch space of one element (body, force) for one Data: what an evaluation writes.
// The element makes it (makeWorkspace(), sized once, at Data creation) and casts it back to its
// own type in its const evaluation methods, so one frozen element can be evaluated for several
// Data at once (model/data.h).
#pragma once

namespace flexmbd {

class ThreadPool;

struct Workspace {
  virtual ~Workspace() = default;
  // The run's threads for an element's own loops (Data sets it; null: this thread only).
  ThreadPool* pool = nullptr;
};

}  // namespace flexmbd
