#pragma once
// Segmentation of a session's streams into motion segments and their time-normalised
// segment vectors (paper §4.1). The session, not the stream, fixes the DOF set, so every
// segment of a session lives in one vector space.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/segment/kcs.hpp"
#include "engine/segment/skeleton_profile.hpp"
#include "engine/skeleton/skeleton.hpp"

namespace mv {

enum class SegmenterKind { kKcs, kFixed, kManual };
std::string to_string(SegmenterKind kind);
std::optional<SegmenterKind> segmenter_kind_from_string(std::string_view text);

struct FixedSegmentOptions {
  /// Window length, seconds (0.75 s ≈ the mean KCS segment on 86_01).
  double length_s = 0.75;
  /// Overlap between consecutive windows, seconds; 0 = tiling windows.
  double overlap_s = 0.0;
  std::string Validate() const;
};

struct SegmentOptions {
  SegmenterKind method = SegmenterKind::kKcs;
  KcsOptions kcs;
  FixedSegmentOptions fixed;
  /// Frames every segment is resampled to (paper: 100).
  int normalized_frames = 100;
  /// Leave out a leading static reference pose that converters insert (see first_motion_frame).
  bool exclude_reference_pose = true;
  /// Channels whose range over the whole session stays below this (degrees) never move
  /// and are left out of segment vectors (DAZ finger, eye and collar channels).
  double moving_channel_tolerance_deg = 0.01;
  std::string Validate() const;
};

/// A half-open frame range [start, end) of one stream.
struct Segment {
  int start = 0;
  int end = 0;
  /// Substructures whose KCS boundary opened this segment (bit i = substructure i);
  /// 0 for the first segment and for fixed or manual segments.
  int sources = 0;
  int length() const { return end - start; }
};

struct StreamSegmentation {
  /// First frame that is motion (1 when frame 0 is a converter's reference pose).
  int first_motion_frame = 0;
  std::vector<Segment> segments;
  /// Segment vectors: one row per segment, normalized_frames × n_dofs values, frame-major
  /// (all DOFs of sample 0, then of sample 1, ...). Degrees, unwrapped.
  Eigen::MatrixXf normalized;
  /// KCS threshold in skeleton units after resolving its unit (0 for other segmenters).
  double threshold_used = 0.0;
};

struct SessionSegmentation {
  std::string profile;
  std::vector<std::string> substructures;
  /// Channel names ("Joint.Zrotation") of the segment DOFs, in vector order.
  std::vector<std::string> dof_names;
  std::vector<StreamSegmentation> streams;
};

/// 1 when frame 0 is a converter's static reference pose, else 0. The rule: frame 0's
/// root rotation channels are all exactly zero (no real capture gives three exact zeros)
/// and some rotation channel jumps by more than 5 degrees from frame 0 to frame 1 (the
/// pose is not continuous with the motion that follows).
int first_motion_frame(const Motion& motion);

/// Uniform windows over [first, n_frames): length and step in frames; the last window
/// is kept when at least half a window long, else merged into the previous one.
std::vector<Segment> fixed_segments(int first, int n_frames, int length, int step);

/// Resamples each segment [s, e) from frames s..e inclusive (clipped to the last frame:
/// neighbours share the boundary posture) with a not-a-knot cubic spline.
/// `angles` = stream frames × DOFs (unwrapped, degrees).
Eigen::MatrixXf normalize_segments(const Eigen::MatrixXd& angles, const std::vector<Segment>& segments,
                                   int normalized_frames);

/// Segments every stream of a session (streams in parallel, substructures in parallel).
/// `manual` (method kManual) gives each stream's segments, in stream frames.
/// Throws std::invalid_argument with a clear message on inconsistent input.
SessionSegmentation segment_session(std::span<const Motion> streams, const ResolvedProfile& profile,
                                    const SegmentOptions& options,
                                    const std::vector<std::vector<Segment>>& manual = {});

}  // namespace mv
