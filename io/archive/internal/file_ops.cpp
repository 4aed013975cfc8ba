#include "io/archive/internal/file_ops.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "io/archive/archive_error.hpp"

namespace mv::io::internal {

namespace {

[[noreturn]] void fail_errno(const std::string& archive_name, const std::string& what) {
  const int error = errno;
  throw ArchiveError(archive_name, "", what + ": " + std::strerror(error));
}

// Closes a file descriptor at scope exit.
struct Descriptor {
  int fd = -1;
  explicit Descriptor(int value) : fd(value) {}
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
};

std::string read_small_file(int fd) {
  char buffer[64] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
  std::string text(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// Copies `size` bytes with copy_file_range (in the kernel, reflinks where the file system
// can); false when the kernel or file system cannot, so the caller falls back.
bool copy_with_copy_file_range(int in, int out, off_t size) {
  off_t done = 0;
  while (done < size) {
    const ssize_t n = ::copy_file_range(in, nullptr, out, nullptr, static_cast<size_t>(size - done), 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;  // EXDEV, ENOSYS, EOPNOTSUPP ...: the caller copies by hand
    if (n == 0) break;        // the source shrank; copy what there is
    done += n;
  }
  return true;
}

bool copy_with_read_write(int in, int out) {
  if (::lseek(in, 0, SEEK_SET) < 0 || ::lseek(out, 0, SEEK_SET) < 0 || ::ftruncate(out, 0) < 0) {
    return false;
  }
  std::vector<char> buffer(std::size_t{1} << 20);
  for (;;) {
    const ssize_t n = ::read(in, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    for (ssize_t written = 0; written < n;) {
      const ssize_t w = ::write(out, buffer.data() + written, static_cast<size_t>(n - written));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) return false;
      written += w;
    }
  }
}

}  // namespace

WriterLock::WriterLock(const std::string& lock_path, const std::string& archive_name) {
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail_errno(archive_name, "cannot open lock file '" + lock_path + "'");
  while (::flock(fd_, LOCK_EX | LOCK_NB) < 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    const std::string holder = read_small_file(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) throw ArchiveBusyError(archive_name, holder);
    errno = error;
    fail_errno(archive_name, "cannot lock '" + lock_path + "'");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) < 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The pid is only for the message another process prints; the lock holds regardless.
  }
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void copy_file(const std::string& from, const std::string& to, const std::string& archive_name) {
  Descriptor in(::open(from.c_str(), O_RDONLY | O_CLOEXEC));
  if (in.fd < 0) fail_errno(archive_name, "cannot open '" + from + "' to copy it");
  struct stat info {};
  if (::fstat(in.fd, &info) < 0) fail_errno(archive_name, "cannot stat '" + from + "'");
  Descriptor out(::open(to.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, info.st_mode & 0777));
  if (out.fd < 0) fail_errno(archive_name, "cannot create '" + to + "'");
  if (copy_with_copy_file_range(in.fd, out.fd, info.st_size)) return;
  if (!copy_with_read_write(in.fd, out.fd)) fail_errno(archive_name, "cannot copy '" + from + "' to '" + to + "'");
}

void sync_file(const std::string& path, const std::string& archive_name) {
  Descriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (file.fd < 0) fail_errno(archive_name, "cannot open '" + path + "' to sync it");
  if (::fsync(file.fd) < 0) fail_errno(archive_name, "fsync of '" + path + "' failed");
}

void sync_parent_directory(const std::string& path, const std::string& archive_name) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  Descriptor directory(::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (directory.fd < 0) fail_errno(archive_name, "cannot open directory '" + parent.string() + "'");
  if (::fsync(directory.fd) < 0) fail_errno(archive_name, "fsync of directory '" + parent.string() + "' failed");
}

void rename_file(const std::string& from, const std::string& to, const std::string& archive_name) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    fail_errno(archive_name, "cannot rename '" + from + "' to '" + to + "'");
  }
}

}  // namespace mv::io::internal
