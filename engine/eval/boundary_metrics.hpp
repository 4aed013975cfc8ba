#pragma once
// Detected segment boundaries (KCS, fixed) against reference boundaries (manual labels),
// within a tolerance in frames (method-notes, Metrics). KCS cuts finer than labelled
// actions, so the headline is recall, reported beside chance recall: the recall that
// random boundaries at the detected density would get.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mv {

struct BoundaryMatchOptions {
  /// A detected boundary d hits a reference boundary r when |d - r| <= tolerance_frames.
  /// Default 60 frames = 0.5 s at the CMU sample's 120 Hz (method-notes); >= 0.
  std::int64_t tolerance_frames = 60;

  /// Empty when valid, otherwise "field = value; violated: condition" (Ceres style).
  std::string Validate() const;
};

/// Counts and ratios of one comparison (or of several pooled).
struct BoundaryAgreement {
  std::int64_t detected_count = 0;
  std::int64_t reference_count = 0;
  /// Pairs of the one-to-one matching: (distance, reference index, detected index) in
  /// increasing order, each pair taken while both of its boundaries are still free.
  std::int64_t matched_count = 0;
  /// Reference boundaries with any detected boundary within the tolerance.
  std::int64_t reference_hits = 0;
  /// Frames within the tolerance of some detected boundary, and all frames.
  std::int64_t covered_frames = 0;
  std::int64_t frame_count = 0;

  /// matched / detected (1 when nothing was detected: no false detections).
  double precision = 1.0;
  /// reference_hits / reference (1 when there is no reference boundary): method-notes'
  /// recall, several references may share one detection.
  double recall = 1.0;
  /// matched / reference (1 when there is no reference boundary).
  double matched_recall = 1.0;
  /// Harmonic mean of precision and matched_recall = 2 matched / (detected + reference).
  double f1 = 1.0;
  /// covered_frames / frame_count: the chance that a boundary placed uniformly at random
  /// has a detected boundary within the tolerance.
  double chance_recall = 0.0;
};

/// Compares boundaries of one stream. `detected` and `reference` are frame indices, strictly
/// increasing, within [0, frame_count]; frame_count > 0. Throws std::invalid_argument otherwise.
BoundaryAgreement compare_boundaries(std::span<const std::int64_t> detected, std::span<const std::int64_t> reference,
                                     std::int64_t frame_count, const BoundaryMatchOptions& options = {});

/// Sums the counts of several streams and recomputes the ratios (micro average).
BoundaryAgreement pool_boundary_agreements(std::span<const BoundaryAgreement> parts);

}  // namespace mv
