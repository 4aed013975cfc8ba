#include "jobs/pipeline/partition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace mv::jobs {

std::vector<int> assign_sessions_to_ranks(const std::vector<std::int64_t>& frames, int ranks) {
  if (ranks < 1) throw std::invalid_argument("ranks = " + std::to_string(ranks) + "; violated: ranks >= 1");
  std::vector<std::size_t> order(frames.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return frames[a] > frames[b]; });
  std::vector<std::int64_t> load(static_cast<std::size_t>(ranks), 0);
  std::vector<int> rank_of(frames.size(), 0);
  for (const std::size_t i : order) {
    const auto least = std::min_element(load.begin(), load.end());  // first minimum: the lower rank
    rank_of[i] = static_cast<int>(least - load.begin());
    *least += frames[i];
  }
  return rank_of;
}

}  // namespace mv::jobs
