#pragma once
// tbb::parallel_for, stated to ThreadSanitizer (thread_sanitizer.hpp): what the caller
// wrote before the loop happens before every body, and every body happens before the
// caller's next statement. Same scheduling, partitioning and results as tbb::parallel_for;
// the engine and jobs call this one.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/parallel/thread_sanitizer.hpp"

namespace mv {

// Index form: body(i) for every i in [first, last).
template <typename Index, typename Body>
void parallel_for(Index first, Index last, const Body& body) {
  const char started = 0, finished = 0;
  happens_before(&started);
  {
    const SchedulerCode scheduler;
    tbb::parallel_for(first, last, [&](Index i) {
      const TaskCode task(&started, &finished);
      body(i);
    });
  }
  happens_after(&finished);
}

// Range form: body(sub_range) over a split of range (tbb::blocked_range and friends).
template <typename Range, typename Body>
void parallel_for(const Range& range, const Body& body) {
  const char started = 0, finished = 0;
  happens_before(&started);
  {
    const SchedulerCode scheduler;
    tbb::parallel_for(range, [&](const Range& part) {
      const TaskCode task(&started, &finished);
      body(part);
    });
  }
  happens_after(&finished);
}

}  // namespace mv
