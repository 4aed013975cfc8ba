// libFuzzer target: the YAML config loader on arbitrary text. ConfigError is the documented
// answer to a bad config; any other exception, crash or UB is a finding. Text after a
// NUL byte is split at newlines into `--set key=value` overrides, so they are fuzzed too.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/config/config.hpp"
#include "io/config/field_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t start = nul + 1;
    while (start <= input.size()) {
      const std::size_t end = std::min(input.find('\n', start), input.size());
      overrides.push_back(input.substr(start, end - start));
      start = end + 1;
    }
  }
  try {
    const mv::io::Config config = mv::io::parse_config(yaml, "fuzz.yaml", overrides);
    // A config that validates must give its canonical stage texts.
    for (const char* stage : {"segment", "derive", "synth"}) {
      (void)mv::io::stage_parameters_yaml(config, stage);
    }
  } catch (const mv::io::ConfigError&) {
  }
  return 0;
}
