#pragma once
// Numbers in messages: the shortest text that reads back to the same double.

#include <charconv>
#include <string>

namespace mv::internal {

inline std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace mv::internal
