#include "engine/segment/segmentation.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/segment/spline.hpp"
#include "engine/segment/unwrap.hpp"

namespace mv {

std::string to_string(SegmenterKind kind) {
  switch (kind) {
    case SegmenterKind::kKcs:
      return "kcs";
    case SegmenterKind::kFixed:
      return "fixed";
    case SegmenterKind::kManual:
      return "manual";
  }
  return "kcs";
}

std::optional<SegmenterKind> segmenter_kind_from_string(std::string_view text) {
  if (text == "kcs") return SegmenterKind::kKcs;
  if (text == "fixed") return SegmenterKind::kFixed;
  if (text == "manual") return SegmenterKind::kManual;
  return std::nullopt;
}

std::string FixedSegmentOptions::Validate() const {
  std::ostringstream why;
  if (!(length_s > 0))
    why << "length_s = " << length_s << "; violated: length_s > 0";
  else if (!(overlap_s >= 0 && overlap_s < length_s))
    why << "overlap_s = " << overlap_s << "; violated: 0 <= overlap_s < length_s";
  return why.str();
}

std::string SegmentOptions::Validate() const {
  if (std::string why = kcs.Validate(); !why.empty()) return "kcs." + why;
  if (std::string why = fixed.Validate(); !why.empty()) return "fixed." + why;
  std::ostringstream why;
  if (normalized_frames < 4)
    why << "normalized_frames = " << normalized_frames << "; violated: normalized_frames >= 4";
  else if (!(moving_channel_tolerance_deg >= 0))
    why << "moving_channel_tolerance_deg = " << moving_channel_tolerance_deg << "; violated: >= 0";
  return why.str();
}

int first_motion_frame(const Motion& motion) {
  if (motion.frame_count() < 2) return 0;
  const Joint& root = motion.skeleton.joints[0];
  for (std::size_t c = 0; c < root.channels.size(); ++c) {
    if (is_rotation(root.channels[c]) && motion.frames(0, root.first_channel + c) != 0.0f) return 0;
  }
  for (const Joint& joint : motion.skeleton.joints) {
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (!is_rotation(joint.channels[c])) continue;
      const int col = joint.first_channel + static_cast<int>(c);
      if (std::abs(motion.frames(1, col) - motion.frames(0, col)) > 5.0f) return 1;
    }
  }
  return 0;
}

std::vector<Segment> fixed_segments(int first, int n_frames, int length, int step) {
  if (length < 1 || step < 1) throw std::invalid_argument("fixed_segments: length and step must be >= 1");
  std::vector<Segment> segments;
  for (int start = first; start < n_frames; start += step) {
    const int end = std::min(n_frames, start + length);
    if (end - start < (length + 1) / 2 && !segments.empty()) {
      segments.back().end = end;  // a short tail joins the previous window
      break;
    }
    segments.push_back({start, end, 0});
    if (end == n_frames) break;
  }
  return segments;
}

Eigen::MatrixXf normalize_segments(const Eigen::MatrixXd& angles, const std::vector<Segment>& segments,
                                   int normalized_frames) {
  const Eigen::Index dofs = angles.cols();
  Eigen::MatrixXf out(static_cast<Eigen::Index>(segments.size()), normalized_frames * dofs);
  mv::parallel_for(std::size_t{0}, segments.size(), [&](std::size_t i) {
    const Segment& s = segments[i];
    const int last = std::min<int>(s.end, static_cast<int>(angles.rows()) - 1);
    const Eigen::MatrixXd resampled = resample_rows(angles, s.start, last, normalized_frames);
    // Row-major flattening = frame-major vector.
    for (int f = 0; f < normalized_frames; ++f) {
      out.row(static_cast<Eigen::Index>(i)).segment(f * dofs, dofs) = resampled.row(f).cast<float>();
    }
  });
  return out;
}

namespace {

std::vector<Segment> segments_from_boundaries(int first, int n_frames, const std::vector<MergedBoundary>& boundaries,
                                              int min_length) {
  std::vector<Segment> segments;
  int start = first;
  int sources = 0;
  for (const MergedBoundary& b : boundaries) {
    const int frame = first + b.frame;
    if (frame - start < min_length) continue;
    segments.push_back({start, frame, sources});
    start = frame;
    sources = b.sources;
  }
  if (n_frames - start < min_length && !segments.empty()) {
    segments.back().end = n_frames;  // too short a tail joins the last segment
  } else {
    segments.push_back({start, n_frames, sources});
  }
  return segments;
}

std::vector<Segment> kcs_segments(const Motion& motion, const ResolvedProfile& profile, const KcsOptions& options,
                                  int first, double& threshold_used) {
  const double fps = motion.fps();
  threshold_used = options.threshold_unit == ThresholdUnit::kBodyHeight
                       ? options.threshold * body_height(motion.skeleton)
                       : options.threshold;
  const int window = static_cast<int>(std::lround(options.window_s * fps));
  const int gap = static_cast<int>(std::lround(options.merge_gap_s * fps));
  const int min_length = std::max(1, static_cast<int>(std::lround(options.min_segment_s * fps)));
  const std::vector<Eigen::MatrixX3d> centroids = substructure_centroids(motion, profile, first);
  std::vector<std::vector<int>> boundaries(centroids.size());
  mv::parallel_for(std::size_t{0}, centroids.size(), [&](std::size_t s) {
    boundaries[s] = kcs_boundaries(centroids[s], threshold_used, window, options.tie_tolerance * threshold_used);
  });
  const int n = motion.frame_count() - first;
  return segments_from_boundaries(first, motion.frame_count(), merge_boundaries(boundaries, gap, n), min_length);
}

// Column of `name` in a stream, or an error naming the stream.
std::vector<int> columns_by_name(const Motion& motion, const std::vector<std::string>& names, std::size_t stream) {
  const std::vector<std::string> all = motion.skeleton.channel_names();
  std::vector<int> columns;
  for (const std::string& name : names) {
    const auto it = std::find(all.begin(), all.end(), name);
    if (it == all.end()) {
      throw std::invalid_argument("stream " + std::to_string(stream) + " has no channel '" + name +
                                  "' that the session's first stream has; a session's streams must share a skeleton");
    }
    columns.push_back(static_cast<int>(it - all.begin()));
  }
  return columns;
}

}  // namespace

SessionSegmentation segment_session(std::span<const Motion> streams, const ResolvedProfile& profile,
                                    const SegmentOptions& options, const std::vector<std::vector<Segment>>& manual) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  if (streams.empty()) throw std::invalid_argument("segment_session: no streams");
  if (options.method == SegmenterKind::kManual && manual.size() != streams.size()) {
    throw std::invalid_argument("manual segmentation needs segments for each of the " + std::to_string(streams.size()) +
                                " streams; got " + std::to_string(manual.size()));
  }
  SessionSegmentation session;
  session.profile = profile.name;
  for (const auto& sub : profile.substructures) session.substructures.push_back(sub.name);
  session.streams.resize(streams.size());
  for (std::size_t i = 0; i < streams.size(); ++i) {
    session.streams[i].first_motion_frame = options.exclude_reference_pose ? first_motion_frame(streams[i]) : 0;
  }

  // The DOF set: profile channels that move somewhere in the session.
  const std::vector<std::string> first_names = streams[0].skeleton.channel_names();
  std::vector<std::string> candidates;
  for (int c : profile.dof_columns) candidates.push_back(first_names[c]);
  std::vector<std::vector<int>> columns(streams.size());
  std::vector<bool> moves(candidates.size(), false);
  for (std::size_t i = 0; i < streams.size(); ++i) {
    columns[i] = columns_by_name(streams[i], candidates, i);
    const int first = session.streams[i].first_motion_frame;
    for (std::size_t d = 0; d < candidates.size(); ++d) {
      const auto column = streams[i].frames.col(columns[i][d]).tail(streams[i].frame_count() - first);
      if (column.size() > 0 && column.maxCoeff() - column.minCoeff() > options.moving_channel_tolerance_deg)
        moves[d] = true;
    }
  }
  for (std::size_t d = 0; d < candidates.size(); ++d) {
    if (moves[d]) session.dof_names.push_back(candidates[d]);
  }
  if (session.dof_names.empty()) throw std::invalid_argument("no segment DOF moves in this session");

  mv::parallel_for(std::size_t{0}, streams.size(), [&](std::size_t i) {
    const Motion& motion = streams[i];
    StreamSegmentation& out = session.streams[i];
    const int first = out.first_motion_frame;
    if (motion.frame_count() - first < 2) {
      throw std::invalid_argument("stream " + std::to_string(i) + " has " + std::to_string(motion.frame_count()) +
                                  " frames; at least 2 motion frames are needed");
    }
    switch (options.method) {
      case SegmenterKind::kKcs:
        out.segments = kcs_segments(motion, profile, options.kcs, first, out.threshold_used);
        break;
      case SegmenterKind::kFixed: {
        const int length = std::max(2, static_cast<int>(std::lround(options.fixed.length_s * motion.fps())));
        const int overlap = static_cast<int>(std::lround(options.fixed.overlap_s * motion.fps()));
        out.segments = fixed_segments(first, motion.frame_count(), length, std::max(1, length - overlap));
        break;
      }
      case SegmenterKind::kManual:
        out.segments = manual[i];
        for (const Segment& s : out.segments) {
          if (s.start < 0 || s.end > motion.frame_count() || s.end - s.start < 2) {
            throw std::invalid_argument("manual segment [" + std::to_string(s.start) + ", " + std::to_string(s.end) +
                                        ") of stream " + std::to_string(i) + " is not inside [0, " +
                                        std::to_string(motion.frame_count()) + ") with at least 2 frames");
          }
        }
        break;
    }
    // Segment DOFs of this stream, in session order, unwrapped along time.
    const Eigen::MatrixXd angles = unwrapped_columns(motion, columns_by_name(motion, session.dof_names, i));
    out.normalized = normalize_segments(angles, out.segments, options.normalized_frames);
  });
  return session;
}

}  // namespace mv
