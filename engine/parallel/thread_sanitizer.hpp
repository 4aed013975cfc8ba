#pragma once
// What ThreadSanitizer needs to be told about oneTBB. Debian's libtbb is not instrumented:
// the hand-over of a task between threads happens inside libtbb.so, so without help every
// parallel_for looks like a race between the thread that prepared the data and the worker
// that reads it, and oneTBB's own header code (task objects, ranges, wait nodes on the
// caller's stack) races with everything. So, in ThreadSanitizer builds only:
// - happens_before / happens_after state the hand-over edges (a release and an acquire on
//   a token address);
// - SchedulerCode marks where a thread runs oneTBB's code (spawning, waiting, stealing)
//   and TaskCode where it runs one of our task bodies. Memory accesses are checked in
//   TaskCode and ignored in SchedulerCode; worker threads start in SchedulerCode (an
//   observer sees them enter). A race in our bodies still shows; one inside oneTBB cannot.
// In every other build these are empty and cost nothing.

#if defined(__SANITIZE_THREAD__)
#define MV_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define MV_THREAD_SANITIZER 1
#endif
#endif

#if defined(MV_THREAD_SANITIZER)
#include <sanitizer/tsan_interface.h>
#include <tbb/task_scheduler_observer.h>

// In the runtime (tsan_interface_ann), not in its public header.
extern "C" void __tsan_ignore_thread_begin();
extern "C" void __tsan_ignore_thread_end();
#endif

namespace mv {

// Everything this thread did so far happens before whatever follows a later
// happens_after(token) on any thread.
inline void happens_before([[maybe_unused]] const void* token) {
#if defined(MV_THREAD_SANITIZER)
  __tsan_release(const_cast<void*>(token));
#endif
}

inline void happens_after([[maybe_unused]] const void* token) {
#if defined(MV_THREAD_SANITIZER)
  __tsan_acquire(const_cast<void*>(token));
#endif
}

// While one lives, this thread runs oneTBB's code: its accesses are not checked.
class SchedulerCode {
 public:
  SchedulerCode() {
#if defined(MV_THREAD_SANITIZER)
    __tsan_ignore_thread_begin();
#endif
  }
  ~SchedulerCode() {
#if defined(MV_THREAD_SANITIZER)
    __tsan_ignore_thread_end();
#endif
  }
  SchedulerCode(const SchedulerCode&) = delete;
  SchedulerCode& operator=(const SchedulerCode&) = delete;
};

// One of our task bodies, run inside SchedulerCode: its accesses are checked. It happens
// after happens_before(`after`) and before whatever follows happens_after(`before`). A
// loop's bodies acquire the caller's token and release another one, so no edge joins two
// bodies: a race between them still shows.
class TaskCode {
 public:
  TaskCode(const void* after, const void* before) : before_(before) {
#if defined(MV_THREAD_SANITIZER)
    __tsan_ignore_thread_end();
#endif
    happens_after(after);
  }
  ~TaskCode() {
    happens_before(before_);
#if defined(MV_THREAD_SANITIZER)
    __tsan_ignore_thread_begin();
#endif
  }
  TaskCode(const TaskCode&) = delete;
  TaskCode& operator=(const TaskCode&) = delete;

 private:
  const void* before_;
};

#if defined(MV_THREAD_SANITIZER)
namespace internal {
// Worker threads run oneTBB's code whenever they are not in one of our bodies. oneTBB
// does not always tell observers that a worker leaves (not when it ends the thread), and
// ThreadSanitizer fails a thread that ends inside an ignore: a thread-local guard ends
// whatever is still open when the thread finishes.
class WorkerIgnores {
 public:
  void enter() {
    __tsan_ignore_thread_begin();
    ++open_;
  }
  void leave() {
    if (open_ == 0) return;
    __tsan_ignore_thread_end();
    --open_;
  }
  ~WorkerIgnores() {
    while (open_ > 0) leave();
  }

 private:
  int open_ = 0;
};
inline thread_local WorkerIgnores worker_ignores;

class WorkersInSchedulerCode : public tbb::task_scheduler_observer {
 public:
  WorkersInSchedulerCode() { observe(true); }
  ~WorkersInSchedulerCode() override { observe(false); }
  void on_scheduler_entry(bool is_worker) override {
    if (is_worker) worker_ignores.enter();
  }
  void on_scheduler_exit(bool is_worker) override {
    if (is_worker) worker_ignores.leave();
  }
};
inline WorkersInSchedulerCode workers_in_scheduler_code;
}  // namespace internal
#endif

}  // namespace mv
