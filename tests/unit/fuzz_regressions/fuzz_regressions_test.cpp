// Replays every input in tests/data/fuzz-regressions/ through the same contract the
// libFuzzer targets (tests/fuzz/) check: a malformed input gives the reader's documented
// error type, never a crash, another exception, or (under scripts/sanitize.sh) a
// sanitizer report. File name prefixes pick the reader: bvh-*, config-*, archive-* (the
// archive reader and verify_archive).
// A crash scripts/fuzz.sh finds is copied here under that prefix once fixed.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/archive/archive.hpp"
#include "io/archive/archive_verify.hpp"
#include "io/config/config.hpp"
#include "io/config/field_reader.hpp"
#include "io/motion/bvh.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(MV_TEST_DATA_DIR) / "fuzz-regressions";

std::vector<fs::path> inputs(const std::string& prefix) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(kDir)) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0) found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST(FuzzRegressions, BvhInputsParseOrGiveAParseError) {
  for (const fs::path& path : inputs("bvh-")) {
    try {
      const Motion motion = parse_bvh(bytes(path), path.filename().string());
      EXPECT_FALSE(format_bvh(motion).empty()) << path;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(path.filename().string() + ":"), std::string::npos) << e.what();
    }
  }
}

TEST(FuzzRegressions, ConfigInputsParseOrGiveAConfigError) {
  for (const fs::path& path : inputs("config-")) {
    const std::string input = bytes(path);
    const std::size_t nul = input.find('\0');
    std::vector<std::string> overrides;
    if (nul != std::string::npos) {  // as tests/fuzz/config_fuzz.cpp splits them
      for (std::size_t start = nul + 1; start <= input.size();) {
        const std::size_t end = std::min(input.find('\n', start), input.size());
        overrides.push_back(input.substr(start, end - start));
        start = end + 1;
      }
    }
    try {
      const Config config = parse_config(input.substr(0, nul), path.filename().string(), overrides);
      EXPECT_FALSE(stage_parameters_yaml(config, "derive").empty()) << path;
    } catch (const ConfigError&) {
    }
  }
}

TEST(FuzzRegressions, ArchiveInputsOpenOrGiveAnArchiveError) {
  for (const fs::path& path : inputs("archive-")) {
    try {
      const ArchiveReader archive(path.string());
      for (const SessionInfo& session : archive.sessions()) {
        for (const StreamInfo& stream : session.streams) (void)archive.read_motion(session.name, stream.name);
      }
    } catch (const ArchiveError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}

// What `inspect --verify` does with them: each object it cannot read is named, nothing crashes.
TEST(FuzzRegressions, ArchiveInputsVerifyOrGiveAnArchiveError) {
  for (const fs::path& path : inputs("archive-")) {
    try {
      for (const DamagedObject& damaged : verify_archive(path.string()).damaged) {
        EXPECT_FALSE(damaged.path.empty() || damaged.error.empty()) << path;
      }
    } catch (const ArchiveError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mv::io
