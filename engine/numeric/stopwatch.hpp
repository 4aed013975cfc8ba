#pragma once
// Wall time of a stage, for summaries and logs.

#include <chrono>

namespace mv {

/// Seconds of steady-clock time since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace mv
