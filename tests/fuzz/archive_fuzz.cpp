// libFuzzer target: the archive opener on arbitrary bytes written to a temporary file,
// then every read a stage makes of the sessions and streams. ArchiveError is the
// documented answer to a damaged or foreign file; anything else is a finding.
// verify_archive (`inspect --verify`) is not called here yet: its link walk crashes inside
// HDF5 1.10.8 on an input it found (tests/data/fuzz-open/README.md), which would stop every
// run at that input until the walk is made safe.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "io/archive/archive.hpp"

namespace {

// One file per fuzzing process, rewritten for every input.
const std::string& scratch_path() {
  static const std::string path = "/tmp/mv_archive_fuzz_" + std::to_string(getpid()) + ".h5";
  return path;
}

void read_everything(const mv::io::ArchiveReader& archive) {
  (void)archive.format_version();
  (void)archive.created_by();
  for (const mv::io::SessionInfo& session : archive.sessions()) {
    for (const mv::io::StreamInfo& stream : session.streams) {
      (void)archive.stream(session.name, stream.name);
      (void)archive.read_motion(session.name, stream.name);
    }
    for (const std::string& child : archive.children(session.object_path())) {
      (void)archive.exists(session.object_path() + "/" + child);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const mv::io::ArchiveReader archive(scratch_path());
    read_everything(archive);
  } catch (const mv::io::ArchiveError&) {
  }
  return 0;
}
