#include "engine/manifold/sequences.hpp"

#include <stdexcept>
#include <string>

namespace mv {

SequenceLayout::SequenceLayout(Eigen::Index n_points, const std::vector<Eigen::Index>& sequence_starts) {
  if (n_points < 0) {
    throw std::invalid_argument("SequenceLayout: n_points = " + std::to_string(n_points) + "; violated: n_points >= 0");
  }
  starts_.push_back(0);
  for (size_t i = 0; i < sequence_starts.size(); ++i) {
    const Eigen::Index b = sequence_starts[i];
    if (b < 0 || b >= n_points) {
      throw std::invalid_argument("sequence break " + std::to_string(b) + " (entry " + std::to_string(i) +
                                  ") is outside [0, " + std::to_string(n_points) + ")");
    }
    if (i > 0 && b <= sequence_starts[i - 1]) {
      throw std::invalid_argument("sequence breaks must be strictly increasing: entry " + std::to_string(i) + " = " +
                                  std::to_string(b) + " follows " + std::to_string(sequence_starts[i - 1]));
    }
    if (b != 0) starts_.push_back(b);
  }
  if (n_points == 0) starts_.clear();
  sequence_of_.resize(static_cast<size_t>(n_points));
  for (size_t s = 0; s < starts_.size(); ++s) {
    const Eigen::Index end = sequence_end(static_cast<Eigen::Index>(s));
    for (Eigen::Index i = starts_[s]; i < end; ++i) {
      sequence_of_[static_cast<size_t>(i)] = static_cast<Eigen::Index>(s);
    }
  }
}

Eigen::Index SequenceLayout::sequence_end(Eigen::Index s) const {
  const size_t next = static_cast<size_t>(s) + 1;
  return next < starts_.size() ? starts_[next] : point_count();
}

}  // namespace mv
