// libFuzzer target: the BVH reader on arbitrary bytes. A ParseError is the documented
// answer to malformed input; any other exception, crash, leak or UB is a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/motion/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const mv::Motion motion = mv::io::parse_bvh(text, "fuzz.bvh");
    // A motion the reader accepts must be one the writer can format (round trip).
    (void)mv::io::format_bvh(motion);
  } catch (const mv::io::ParseError&) {
  }
  return 0;
}
