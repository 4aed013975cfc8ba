#pragma once
// Moving labels between segments and frames, so that derived clusters (one id per segment)
// and labelled actions (one label per frame range) can be compared (method-notes, Metrics):
// a segment takes the label covering most of its frames; at frame level each frame takes its
// segment's cluster id.

#include <cstdint>
#include <span>
#include <vector>

namespace mv {

/// Id given to frames (or segments) that no range covers.
inline constexpr int kUnlabelled = -1;

/// Half-open frame range [start, end), 0 <= start < end.
struct FrameRange {
  std::int64_t start = 0;
  std::int64_t end = 0;
};

/// A frame range carrying an id: a segment's cluster, or a labelled action.
struct LabelledRange {
  std::int64_t start = 0;
  std::int64_t end = 0;
  int label = 0;
};

/// Per-frame ids for frames 0 .. frame_count-1: each frame takes the id of the range that
/// covers it; frames no range covers get `unlabelled`. Where ranges overlap, the first range
/// in the given order wins. Throws std::invalid_argument for an empty or reversed range, or
/// one reaching outside [0, frame_count).
std::vector<int> frame_labels(std::span<const LabelledRange> ranges, std::int64_t frame_count,
                              int unlabelled = kUnlabelled);

/// The label of each segment: the label value covering most of its frames (overlaps of
/// several ranges with the same label add up). Ties go to the label that covers an earlier
/// frame of the segment. A segment no label range touches gets `unlabelled`.
/// Throws std::invalid_argument for an empty or reversed range.
std::vector<int> majority_labels(std::span<const FrameRange> segments, std::span<const LabelledRange> labels,
                                 int unlabelled = kUnlabelled);

/// Two label sequences restricted to the positions where both are labelled.
struct LabelledPairs {
  std::vector<int> reference;
  std::vector<int> clusters;
};

/// Keeps position i when reference[i] != unlabelled and clusters[i] != unlabelled (frames
/// outside every labelled action or every segment take no part in a comparison).
/// Throws std::invalid_argument when the sizes differ.
LabelledPairs labelled_pairs(std::span<const int> reference, std::span<const int> clusters,
                             int unlabelled = kUnlabelled);

}  // namespace mv
