#pragma once
// Kinematic Centroid Segmentation (paper §4.1, method-notes "KCS").
//
// Each kinematic substructure (a set of joints: left arm, right arm, torso) is reduced to
// the centroid of its joints expressed in the root frame, so that walking and turning do
// not dominate. From the current boundary b the distance d(t) = |c(t) - c(b)| grows as
// the limb moves away; the next boundary is the first frame whose distance exceeds the
// threshold and is the maximum of the centred window around it (the far end of a
// stroke). The boundaries of all substructures are then merged.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/segment/skeleton_profile.hpp"
#include "engine/skeleton/skeleton.hpp"

namespace mv {

enum class ThresholdUnit {
  /// Fraction of the body height (rest-pose vertical extent): transfers across subjects
  /// and across files whose length units differ (cm, inches, CMU units).
  kBodyHeight,
  /// Skeleton length units, as in the file.
  kSkeletonUnits,
};
std::string to_string(ThresholdUnit unit);
std::optional<ThresholdUnit> threshold_unit_from_string(std::string_view text);

struct KcsOptions {
  /// Distance a centroid must move away from the last boundary before a new one can be
  /// placed. Default 0.064 body heights = method-notes' 0.10 m on a 1.57 m subject.
  double threshold = 0.064;
  ThresholdUnit threshold_unit = ThresholdUnit::kBodyHeight;
  /// Half-width of the centred window in which a boundary must be the maximum, seconds
  /// (method-notes: ±30 frames at 120 Hz).
  double window_s = 0.25;
  /// Boundaries of different substructures closer than this are merged, seconds
  /// (method-notes: 30 frames at 120 Hz).
  double merge_gap_s = 0.25;
  /// No segment is shorter than this, seconds (boundaries that would make one are dropped).
  double min_segment_s = 0.25;
  /// Distances within this fraction of the threshold of the window's maximum count as the
  /// maximum, and the earliest of them is the boundary; 0 = the strict maximum (method-notes).
  /// The far end of a stroke is often a plateau whose strict maximum is placed by capture
  /// jitter (on 86_01, wiggles of ~0.5 % of the threshold), which another frame rate samples
  /// differently (issue #12); the earliest near-maximum is a continuous-time definition.
  double tie_tolerance = 0.0;

  /// Empty when valid, else "field = value; violated: condition".
  std::string Validate() const;
};

/// Rest-pose (all channels zero) vertical (Y) extent of joints and End Sites, skeleton units.
double body_height(const Skeleton& skeleton);

/// Centroid trajectory of each substructure in the root frame: one T × 3 matrix each,
/// for frames [first_frame, n_frames). Parallel over frames, deterministic.
std::vector<Eigen::MatrixX3d> substructure_centroids(const Motion& motion, const ResolvedProfile& profile,
                                                     int first_frame);

/// Greedy KCS boundaries of one centroid trajectory (rows = frames, local indices).
/// Returns the boundaries strictly inside (0, T), increasing. With `tolerance` > 0 (skeleton
/// units) a frame is a boundary when its distance is above the threshold and within
/// `tolerance` of its window's maximum.
std::vector<int> kcs_boundaries(const Eigen::MatrixX3d& centroid, double threshold, int window, double tolerance = 0.0);

/// A merged boundary and the substructures that contributed to it (bit i = substructure i).
struct MergedBoundary {
  int frame = 0;
  int sources = 0;
};

/// Merges per-substructure boundaries (method-notes): sort the union; a group starts at a
/// boundary and takes every later boundary within `gap` frames of its first; the group
/// becomes its rounded mean; a merged boundary within `gap` of the previous one or of
/// `end` is dropped.
std::vector<MergedBoundary> merge_boundaries(const std::vector<std::vector<int>>& per_substructure, int gap, int end);

}  // namespace mv
