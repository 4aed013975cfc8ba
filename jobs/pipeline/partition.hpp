#pragma once
// Which process takes which sessions in a distributed run: balanced by frame count with
// the longest-processing-time rule (largest session first, to the least loaded rank; ties
// to the lower rank), so every rank computes the same assignment on its own.

#include <cstdint>
#include <vector>

namespace mv::jobs {

/// rank of each session, for `frames[i]` frames in session i and `ranks` ≥ 1 processes.
std::vector<int> assign_sessions_to_ranks(const std::vector<std::int64_t>& frames, int ranks);

}  // namespace mv::jobs
