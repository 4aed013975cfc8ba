#pragma once
// The one error type of the archive: which file, which object inside it, what went wrong.
// what() reads "A.h5:/sessions/s/streams/t/frames: cannot read dataset (HDF5: ...)".

#include <stdexcept>
#include <string>

namespace mv::io {

class ArchiveError : public std::runtime_error {
 public:
  /// `object` is the HDF5 path inside the file ("" when the error concerns the whole file).
  ArchiveError(const std::string& file, const std::string& object, const std::string& message)
      : std::runtime_error(file + (object.empty() ? "" : ":" + object) + ": " + message),
        file_(file),
        object_(object) {}
  /// A message that already says where ("A.h5:/sessions/s: ...").
  explicit ArchiveError(const std::string& whole_message) : std::runtime_error(whole_message) {}

  const std::string& file() const { return file_; }
  const std::string& object() const { return object_; }

 protected:
  void set_file(const std::string& file) { file_ = file; }

 private:
  std::string file_;
  std::string object_;
};

/// Another process holds the archive's writer lock; the caller should retry later.
class ArchiveBusyError : public ArchiveError {
 public:
  ArchiveBusyError(const std::string& file, const std::string& holder_pid)
      : ArchiveError("archive " + file + " is in use by another motionvocab process (pid " +
                     (holder_pid.empty() ? std::string("unknown") : holder_pid) + ")") {
    set_file(file);
  }
};

}  // namespace mv::io
