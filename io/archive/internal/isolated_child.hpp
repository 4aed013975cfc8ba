#pragma once
// Read-only work run in a forked child process whose results come back as records over a
// pipe. HDF5 1.10.8 can crash (SIGSEGV inside its B-tree code) on a damaged file where no
// check of ours can see it coming; in a child, such a crash costs only the object being
// read, and the caller learns exactly how many records arrived before it.

#include <functional>
#include <string>
#include <string_view>

namespace mv::io::internal {

/// The child's end of the pipe. Each record is a kind byte and a payload.
class RecordWriter {
 public:
  explicit RecordWriter(int fd) : fd_(fd) {}
  void write(char kind, std::string_view payload);

 private:
  int fd_;
};

struct ChildEnd {
  /// The work returned and the child exited 0.
  bool clean = false;
  /// How it ended otherwise: "killed by signal 11 (Segmentation fault)", "exited with status 1".
  std::string how;
};

/// Runs `work` in a child process (which ends by _exit: no atexit handlers, no flushing of
/// the parent's buffers) and hands each record to `on_record` in the parent, in order, as
/// it arrives. An exception from `work` ends the child unclean. Throws std::runtime_error
/// when no child can be started.
ChildEnd run_in_child(const std::function<void(RecordWriter&)>& work,
                      const std::function<void(char kind, std::string payload)>& on_record);

}  // namespace mv::io::internal
