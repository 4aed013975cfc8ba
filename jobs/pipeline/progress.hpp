#pragma once
// Progress of a run: sessions done of the total, what each session in flight is doing,
// frames per second, and the time left. On a terminal one line redrawn in place; otherwise
// (CI, cluster logs) a plain log line at a steady interval. Silent when quiet.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace mv::jobs {

struct ProgressOptions {
  enum class Mode { automatic, terminal, lines, quiet };
  Mode mode = Mode::automatic;
  /// Seconds between log lines when not on a terminal (a terminal redraws 4 times a second).
  double interval_s = 10.0;
};

class Progress {
 public:
  /// `total_bytes`: size of every input file; the share finished drives the estimate.
  Progress(int total_sessions, std::int64_t total_bytes, ProgressOptions options);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Session `slot` (its index in the run) entered `stage`.
  void stage_started(std::size_t slot, const std::string& session, const std::string& stage);
  /// Session `slot` finished all its stages (or failed): its bytes and frames count as done.
  void session_finished(std::size_t slot, std::int64_t bytes, std::int64_t frames);
  /// Stops the display and clears the terminal line.
  void finish();

 private:
  void loop();
  std::string line() const;

  const int total_sessions_;
  const std::int64_t total_bytes_;
  const bool terminal_;
  const bool quiet_;
  const double interval_s_;
  const std::chrono::steady_clock::time_point start_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  int sessions_done_ = 0;
  std::int64_t bytes_done_ = 0;
  std::int64_t frames_done_ = 0;
  /// slot -> "session: stage" for sessions in flight.
  std::map<std::size_t, std::string> in_flight_;
  std::thread thread_;
};

}  // namespace mv::jobs
