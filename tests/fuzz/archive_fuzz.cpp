// libFuzzer target: the archive opener on arbitrary bytes written to a temporary file,
// then every read a stage makes of the sessions and streams. ArchiveError is the
// documented answer to a damaged or foreign file; anything else is a finding. Then
// verify_archive (`inspect --verify`): its HDF5 work runs in child processes, so what this
// checks in-process is that a crashing child is reported, never fatal.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "io/archive/archive.hpp"
#include "io/archive/archive_verify.hpp"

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
  try {
    for (const mv::io::DamagedObject& damaged : mv::io::verify_archive(scratch_path()).damaged) {
      if (damaged.path.empty() || damaged.error.empty()) __builtin_trap();
    }
  } catch (const mv::io::ArchiveError&) {
  }
  return 0;
}
