#pragma once
// The POSIX side of atomic commits: the writer lock, a fast whole-file copy, fsync and
// rename. Errors throw ArchiveError naming the archive.

#include <string>

namespace mv::io::internal {

/// Exclusive, non-blocking flock on `<archive>.lock`, holding the owner's pid as text.
/// Released when destroyed or when the process dies (the kernel drops flock locks), so a
/// killed writer never blocks the next one. The lock file itself stays (removing it would
/// race with a process that has just opened it).
class WriterLock {
 public:
  /// Throws ArchiveBusyError when held elsewhere (another process, or another open of
  /// the same file in this process).
  WriterLock(const std::string& lock_path, const std::string& archive_name);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

/// Copies `from` to `to` (created or truncated), in the kernel where it can.
void copy_file(const std::string& from, const std::string& to, const std::string& archive_name);
/// fsync of a file's data and metadata.
void sync_file(const std::string& path, const std::string& archive_name);
/// fsync of the directory holding `path`, which makes a rename inside it durable.
void sync_parent_directory(const std::string& path, const std::string& archive_name);
/// rename(2): atomic replacement of `to`.
void rename_file(const std::string& from, const std::string& to, const std::string& archive_name);

}  // namespace mv::io::internal
