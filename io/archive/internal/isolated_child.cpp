#include "io/archive/internal/isolated_child.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace mv::io::internal {

namespace {

// A record is [kind][4-byte length][payload]; the length is in host order (same machine).
constexpr std::size_t kHeader = 1 + sizeof(std::uint32_t);

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Fills `size` bytes; false at end of file (the child is gone) or on error.
bool read_all(int fd, char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

std::string describe(int status) {
  if (WIFSIGNALED(status)) {
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended with wait status " + std::to_string(status);
}

}  // namespace

void RecordWriter::write(char kind, std::string_view payload) {
  char header[kHeader];
  header[0] = kind;
  const auto length = static_cast<std::uint32_t>(payload.size());
  std::memcpy(header + 1, &length, sizeof length);
  // A parent that stopped reading is gone too; nothing is left to tell.
  if (!write_all(fd_, header, kHeader) || !write_all(fd_, payload.data(), payload.size())) ::_exit(4);
}

ChildEnd run_in_child(const std::function<void(RecordWriter&)>& work,
                      const std::function<void(char kind, std::string payload)>& on_record) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start a child process: ") + std::strerror(error));
  }
  if (pid == 0) {
    // The child dies by the signal itself: a sanitizer's or libFuzzer's handler would report
    // a crash inside HDF5 as a finding of the parent's run (and libFuzzer would save a crash
    // input), though the parent handles it.
    for (const int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(signal, SIG_DFL);
    ::close(fds[0]);
    RecordWriter writer(fds[1]);
    int code = 0;
    try {
      work(writer);
    } catch (...) {
      code = 3;
    }
    ::close(fds[1]);
    ::_exit(code);
  }
  ::close(fds[1]);
  char header[kHeader];
  std::string payload;
  int status = 0;
  const auto reap = [&] {
    ::close(fds[0]);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  };
  try {
    while (read_all(fds[0], header, kHeader)) {
      std::uint32_t length = 0;
      std::memcpy(&length, header + 1, sizeof length);
      payload.resize(length);
      if (!read_all(fds[0], payload.data(), length)) break;  // the child died mid-record
      on_record(header[0], std::move(payload));
      payload = std::string();
    }
  } catch (...) {
    ::kill(pid, SIGKILL);
    reap();
    throw;
  }
  reap();
  ChildEnd end;
  end.clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!end.clean) end.how = describe(status);
  return end;
}

}  // namespace mv::io::internal
