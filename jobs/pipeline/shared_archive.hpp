#pragma once
// The run's one archive writer, shared by the sessions in flight. HDF5 is built serial,
// so every access goes through with(), one at a time; compute happens outside it.
//
// Why isolate: a thread holding the lock may wait inside a parallel loop (ingest parses
// files in parallel). Without isolation TBB could hand it another session's task, which
// would then ask for the lock the thread already holds. Inside this_task_arena::isolate
// it only runs work spawned by the locked section itself.
//
// Commits are batched: each is a copy of the whole archive (archive.hpp), so stages do
// not commit; with() commits when `commit_interval_s` has passed since the last one, and
// commit_now() at the end. Every locked section leaves complete groups only, so whatever
// is committed is consistent; a kill loses at most one interval of work.

#include <tbb/task_arena.h>

#include <chrono>
#include <mutex>
#include <type_traits>
#include <utility>

#include "io/archive/archive.hpp"

namespace mv::jobs {

class SharedArchive {
 public:
  SharedArchive(io::ArchiveWriter& writer, double commit_interval_s)
      : writer_(writer), interval_(commit_interval_s), last_commit_(Clock::now()) {}

  /// Runs `f(writer)` with the archive to itself, then commits if the interval has passed.
  template <class F>
  auto with(F&& f) -> decltype(f(std::declval<io::ArchiveWriter&>())) {
    using Result = decltype(f(std::declval<io::ArchiveWriter&>()));
    std::lock_guard<std::mutex> lock(mutex_);
    if constexpr (std::is_void_v<Result>) {
      tbb::this_task_arena::isolate([&] { f(writer_); });
      commit_if_due();
    } else {
      Result result = tbb::this_task_arena::isolate([&] { return f(writer_); });
      commit_if_due();
      return result;
    }
  }

  /// Publishes everything written so far.
  void commit_now() {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_.commit();
    last_commit_ = Clock::now();
  }

 private:
  using Clock = std::chrono::steady_clock;

  void commit_if_due() {
    if (!writer_.has_uncommitted_changes()) return;
    if (std::chrono::duration<double>(Clock::now() - last_commit_).count() < interval_) return;
    writer_.commit();
    last_commit_ = Clock::now();
  }

  io::ArchiveWriter& writer_;
  double interval_;
  Clock::time_point last_commit_;
  std::mutex mutex_;
};

}  // namespace mv::jobs
