#include "jobs/pipeline/progress.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace mv::jobs {

namespace {

std::string duration_text(double seconds) {
  if (seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

}  // namespace

Progress::Progress(int total_sessions, std::int64_t total_bytes, ProgressOptions options)
    : total_sessions_(total_sessions),
      total_bytes_(total_bytes),
      terminal_(options.mode == ProgressOptions::Mode::terminal ||
                (options.mode == ProgressOptions::Mode::automatic && stderr_is_terminal())),
      quiet_(options.mode == ProgressOptions::Mode::quiet),
      interval_s_(terminal_ ? 0.25 : options.interval_s),
      start_(std::chrono::steady_clock::now()) {
  if (!quiet_) thread_ = std::thread([this] { loop(); });
}

Progress::~Progress() { finish(); }

void Progress::stage_started(std::size_t slot, const std::string& session, const std::string& stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  in_flight_[slot] = session.empty() ? fmt::format("#{}: {}", slot + 1, stage) : fmt::format("{}: {}", session, stage);
}

void Progress::session_finished(std::size_t slot, std::int64_t bytes, std::int64_t frames) {
  std::lock_guard<std::mutex> lock(mutex_);
  in_flight_.erase(slot);
  ++sessions_done_;
  bytes_done_ += bytes;
  frames_done_ += frames;
}

void Progress::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (terminal_ && !quiet_) std::fputs("\r\033[K", stderr);
}

std::string Progress::line() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(frames_done_) / elapsed : 0.0;
  // Time left from the share of input bytes finished (known before any file is parsed).
  const double eta = bytes_done_ > 0 && total_bytes_ > 0
                         ? elapsed * static_cast<double>(total_bytes_ - bytes_done_) / static_cast<double>(bytes_done_)
                         : -1.0;
  std::string doing;
  for (const auto& [slot, what] : in_flight_) {
    if (!doing.empty()) doing.append(", ");
    doing.append(what);
  }
  return fmt::format("{}/{} sessions, {:.0f} frames/s, elapsed {}, ETA {}{}{}", sessions_done_, total_sessions_, rate,
                     duration_text(elapsed), duration_text(eta), doing.empty() ? "" : " | ", doing);
}

void Progress::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::duration<double>(interval_s_), [this] { return stopping_; });
    if (stopping_) break;
    const std::string text = line();
    if (terminal_) {
      std::fprintf(stderr, "\r\033[K%s", text.c_str());
      std::fflush(stderr);
    } else {
      spdlog::info("progress: {}", text);
    }
  }
}

}  // namespace mv::jobs
