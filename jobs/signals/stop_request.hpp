#pragma once
// A process-wide stop request: SIGINT or SIGTERM asks the running job to stop at its next
// safe point (between files, sessions or stages) rather than mid-write. The stage that
// sees the request throws StopRequested; unwinding destroys the ArchiveWriter, which
// removes the uncommitted partial, so the archive stays as last committed and a rerun
// resumes from there. main() maps StopRequested to exit code 128 + signal (130 for
// SIGINT, 143 for SIGTERM), as shells do. A second signal kills at once (default action):
// still safe, since the archive is copy-on-write.

#include <exception>
#include <string>

namespace mv::jobs {

/// Thrown at a safe point after a stop request. Deliberately not a std::runtime_error,
/// so handlers that turn runtime errors into "this session failed" let it through.
class StopRequested : public std::exception {
 public:
  explicit StopRequested(int signal);
  const char* what() const noexcept override { return message_.c_str(); }
  /// The signal that asked to stop (SIGINT, SIGTERM).
  int signal() const noexcept { return signal_; }
  /// 128 + signal.
  int exit_code() const noexcept { return 128 + signal_; }

 private:
  int signal_;
  std::string message_;
};

/// Installs the SIGINT and SIGTERM handlers (once per process; main() calls it). Also
/// ignores SIGXFSZ, so exceeding a file-size limit is a failed write (EFBIG) with an
/// error message instead of a silent kill.
void install_stop_handlers();

/// True once SIGINT or SIGTERM has arrived (or request_stop was called).
bool stop_requested() noexcept;

/// Throws StopRequested when a stop has been requested; call at safe points only.
void throw_if_stop_requested();

/// Records a stop request as if `signal` had arrived (tests; also async-signal-safe).
void request_stop(int signal) noexcept;
/// Forgets a stop request (tests).
void clear_stop_request() noexcept;

}  // namespace mv::jobs
