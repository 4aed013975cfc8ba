#pragma once
// Where the sequences (streams) of a point matrix begin. Points are rows in temporal order;
// a sequence break at index b means point b starts a new sequence, so b−1 and b are not
// temporal neighbours: no WTN edge, no CTN test and no trivial window spans a break.

#include <Eigen/Core>
#include <vector>

namespace mv {

class SequenceLayout {
 public:
  /// `sequence_starts`: indices where a new sequence starts, strictly increasing, each in
  /// [0, n_points). 0 may be given or not (the first sequence always starts at 0).
  /// Throws std::invalid_argument otherwise.
  SequenceLayout(Eigen::Index n_points, const std::vector<Eigen::Index>& sequence_starts = {});

  Eigen::Index point_count() const { return static_cast<Eigen::Index>(sequence_of_.size()); }
  Eigen::Index sequence_count() const { return static_cast<Eigen::Index>(starts_.size()); }
  /// Sequence number (0-based, in temporal order) of point i.
  Eigen::Index sequence_of(Eigen::Index i) const { return sequence_of_[static_cast<size_t>(i)]; }
  /// True when i+1 exists and belongs to the same sequence as i.
  bool has_successor(Eigen::Index i) const { return i + 1 < point_count() && sequence_of(i + 1) == sequence_of(i); }
  /// First point of every sequence, starting with 0.
  const std::vector<Eigen::Index>& starts() const { return starts_; }
  /// One past the last point of sequence s.
  Eigen::Index sequence_end(Eigen::Index s) const;

 private:
  std::vector<Eigen::Index> starts_;
  std::vector<Eigen::Index> sequence_of_;
};

}  // namespace mv
