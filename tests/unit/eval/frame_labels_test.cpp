#include "engine/eval/frame_labels.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace mv {
namespace {

TEST(FrameLabels, EachFrameTakesItsSegmentsId) {
  const std::vector<LabelledRange> segments = {{0, 3, 5}, {3, 7, 2}, {8, 10, 5}};
  EXPECT_EQ(frame_labels(segments, 11), (std::vector<int>{5, 5, 5, 2, 2, 2, 2, -1, 5, 5, -1}));
  EXPECT_EQ(frame_labels(segments, 10, 99), (std::vector<int>{5, 5, 5, 2, 2, 2, 2, 99, 5, 5}));
}

TEST(FrameLabels, OverlappingRangesFirstListedWins) {
  const std::vector<LabelledRange> overlapping = {{2, 6, 1}, {0, 4, 0}};
  EXPECT_EQ(frame_labels(overlapping, 6), (std::vector<int>{0, 0, 1, 1, 1, 1}));
}

TEST(FrameLabels, RejectsBadRanges) {
  EXPECT_THROW(frame_labels(std::vector<LabelledRange>{{3, 3, 0}}, 10), std::invalid_argument);
  EXPECT_THROW(frame_labels(std::vector<LabelledRange>{{4, 2, 0}}, 10), std::invalid_argument);
  EXPECT_THROW(frame_labels(std::vector<LabelledRange>{{-1, 2, 0}}, 10), std::invalid_argument);
  EXPECT_THROW(frame_labels(std::vector<LabelledRange>{{5, 11, 0}}, 10), std::invalid_argument);
  EXPECT_NO_THROW(frame_labels(std::vector<LabelledRange>{{5, 10, 0}}, 10));
}

TEST(MajorityLabels, LabelCoveringMostFramesWins) {
  const std::vector<LabelledRange> labels = {{0, 4, 0}, {4, 10, 1}, {10, 30, 2}};
  const std::vector<FrameRange> segments = {{0, 10}, {2, 6}, {8, 25}, {30, 40}, {25, 35}};
  // [0,10): 4 of label 0, 6 of label 1. [2,6): 2 and 2, tie -> the earlier (0).
  // [8,25): 2 of 1, 15 of 2. [30,40): nothing. [25,35): partly covered, 5 of 2.
  EXPECT_EQ(majority_labels(segments, labels), (std::vector<int>{1, 0, 2, -1, 2}));
}

TEST(MajorityLabels, CoverageOfOneLabelAddsUpAcrossItsRanges) {
  // Label 7 in two pieces (3 + 3 frames) beats label 4 in one piece of 4.
  const std::vector<LabelledRange> labels = {{0, 3, 7}, {3, 7, 4}, {7, 10, 7}};
  EXPECT_EQ(majority_labels(std::vector<FrameRange>{{0, 10}}, labels), std::vector<int>{7});
}

TEST(MajorityLabels, TiesGoToTheEarlierLabelWhateverTheListOrder) {
  const std::vector<LabelledRange> labels = {{5, 10, 3}, {0, 5, 8}};
  EXPECT_EQ(majority_labels(std::vector<FrameRange>{{0, 10}}, labels), std::vector<int>{8});
  EXPECT_EQ(majority_labels(std::vector<FrameRange>{{1, 9}}, labels), std::vector<int>{8});
  EXPECT_EQ(majority_labels(std::vector<FrameRange>{{2, 10}}, labels), std::vector<int>{3});
}

TEST(MajorityLabels, AgreesWithCountingFrameByFrame) {
  // Random non-overlapping label ranges with gaps; random segments. Oracle: per-frame
  // labels, count per segment, ties to the label seen first.
  std::mt19937_64 rng(9);
  std::vector<LabelledRange> labels;
  for (std::int64_t f = 0; f < 3000;) {
    const std::int64_t length = 1 + static_cast<std::int64_t>(rng() % 120);
    if (rng() % 5 != 0) labels.push_back({f, std::min<std::int64_t>(f + length, 3000), static_cast<int>(rng() % 4)});
    f += length;
  }
  const std::vector<int> per_frame = frame_labels(labels, 3000);
  std::vector<FrameRange> segments;
  for (int i = 0; i < 400; ++i) {
    const auto start = static_cast<std::int64_t>(rng() % 2950);
    segments.push_back({start, start + 1 + static_cast<std::int64_t>(rng() % 50)});
  }
  const std::vector<int> result = majority_labels(segments, labels);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    std::vector<int> count(4, 0);
    std::vector<std::int64_t> first(4, -1);
    for (std::int64_t f = segments[s].start; f < segments[s].end; ++f) {
      const int label = per_frame[f];
      if (label < 0) continue;
      if (count[label]++ == 0) first[label] = f;
    }
    int best = -1;
    for (int label = 0; label < 4; ++label) {
      if (count[label] == 0) continue;
      if (best < 0 || count[label] > count[best] || (count[label] == count[best] && first[label] < first[best])) {
        best = label;
      }
    }
    EXPECT_EQ(result[s], best) << "segment " << s;
  }
}

TEST(LabelledPairs, DropsPositionsUnlabelledOnEitherSide) {
  const std::vector<int> reference = {0, -1, 1, 1, 2};
  const std::vector<int> clusters = {4, 4, -1, 5, 5};
  const LabelledPairs pairs = labelled_pairs(reference, clusters);
  EXPECT_EQ(pairs.reference, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(pairs.clusters, (std::vector<int>{4, 5, 5}));
  EXPECT_THROW(labelled_pairs(reference, std::vector<int>{1}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
