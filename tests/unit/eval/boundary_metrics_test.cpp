#include "engine/eval/boundary_metrics.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <vector>

namespace mv {
namespace {

using Boundaries = std::vector<std::int64_t>;

BoundaryAgreement compare(const Boundaries& detected, const Boundaries& reference, std::int64_t frame_count,
                          std::int64_t tolerance) {
  BoundaryMatchOptions options;
  options.tolerance_frames = tolerance;
  return compare_boundaries(detected, reference, frame_count, options);
}

TEST(BoundaryMatchOptions, DefaultIsHalfASecondAt120HzAndValid) {
  const BoundaryMatchOptions options;
  EXPECT_EQ(options.tolerance_frames, 60);
  EXPECT_EQ(options.Validate(), "");
  BoundaryMatchOptions bad;
  bad.tolerance_frames = -1;
  EXPECT_EQ(bad.Validate(), "tolerance_frames = -1; violated: tolerance_frames >= 0");
  EXPECT_THROW(compare_boundaries(Boundaries{}, Boundaries{}, 10, bad), std::invalid_argument);
}

TEST(BoundaryMetrics, HandComputedPrecisionRecallF1) {
  // 10 matches 12 and 50 matches 48; 100 is a false detection; 200 is missed.
  const BoundaryAgreement a = compare({10, 50, 100}, {12, 48, 200}, 300, 5);
  EXPECT_EQ(a.matched_count, 2);
  EXPECT_EQ(a.reference_hits, 2);
  EXPECT_DOUBLE_EQ(a.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.matched_recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.f1, 2.0 / 3.0);
  // Frames within 5 of 10, 50, 100: three runs of 11.
  EXPECT_EQ(a.covered_frames, 33);
  EXPECT_DOUBLE_EQ(a.chance_recall, 33.0 / 300.0);
}

TEST(BoundaryMetrics, ToleranceIsInclusive) {
  EXPECT_EQ(compare({10}, {15}, 100, 5).matched_count, 1);
  EXPECT_EQ(compare({10}, {15}, 100, 4).matched_count, 0);
  EXPECT_EQ(compare({15}, {10}, 100, 5).reference_hits, 1);
  EXPECT_EQ(compare({10}, {10}, 100, 0).matched_count, 1);
}

TEST(BoundaryMetrics, OneDetectionServesOneReferenceButRecallCountsAnyHit) {
  // References 8 and 11 both lie within 5 of the single detection 10; the closer one (11)
  // takes it. Method-notes' recall counts both as found.
  const BoundaryAgreement a = compare({10}, {8, 11}, 100, 5);
  EXPECT_EQ(a.matched_count, 1);
  EXPECT_EQ(a.reference_hits, 2);
  EXPECT_DOUBLE_EQ(a.recall, 1.0);
  EXPECT_DOUBLE_EQ(a.matched_recall, 0.5);
  EXPECT_DOUBLE_EQ(a.precision, 1.0);
  EXPECT_DOUBLE_EQ(a.f1, 2.0 / 3.0);
}

TEST(BoundaryMetrics, EqualDistancesGoToTheLowerIndex) {
  // Detections 10 and 14 are both 2 from reference 12; detection 0 (10) takes it, and
  // reference 7, which only 10 can reach, is left unmatched. Had 14 taken it: two matches.
  EXPECT_EQ(compare({10, 14}, {7, 12}, 100, 3).matched_count, 1);
  // References 10 and 14 are both 2 from detection 12; reference 0 takes it, and 14 then
  // matches 17. Had 14 taken it, 10 would be left with nothing: one match.
  EXPECT_EQ(compare({12, 17}, {10, 14}, 100, 3).matched_count, 2);
}

TEST(BoundaryMetrics, MatchingIsGreedyClosestFirstNotMaximal) {
  // References 2 and 5, detections 4 and 7, tolerance 2. The closest pair (5, 4) goes first,
  // leaving 2 with nothing and 7 with a taken reference: one match, although 2-4 and 5-7
  // would be two. The rule is the one stated, and recall (any hit) still finds both.
  const BoundaryAgreement a = compare({4, 7}, {2, 5}, 20, 2);
  EXPECT_EQ(a.matched_count, 1);
  EXPECT_EQ(a.reference_hits, 2);
  EXPECT_DOUBLE_EQ(a.precision, 0.5);
  EXPECT_DOUBLE_EQ(a.recall, 1.0);
}

TEST(BoundaryMetrics, ChanceRecallCoversMergedClippedWindows) {
  // 0 and 100 (= frame_count) clip at the ends; 20 and 25 overlap.
  const BoundaryAgreement a = compare({0, 20, 25, 100}, {}, 100, 10);
  // [0,10] u [10,35] u [90,99] = frames 0..35 and 90..99.
  EXPECT_EQ(a.covered_frames, 36 + 10);
  EXPECT_DOUBLE_EQ(a.chance_recall, 0.46);
  // No reference boundaries: recall is vacuously 1 and every detection is false.
  EXPECT_DOUBLE_EQ(a.recall, 1.0);
  EXPECT_DOUBLE_EQ(a.precision, 0.0);
}

TEST(BoundaryMetrics, ChanceRecallIsTheRecallOfUniformRandomReferences) {
  // The fraction of frames near a detection is the hit rate of a reference boundary placed
  // uniformly at random: check by counting over every possible single reference.
  const Boundaries detected = {37, 90, 95, 300, 512};
  const std::int64_t frames = 600;
  std::int64_t hits = 0;
  for (std::int64_t r = 0; r < frames; ++r) hits += compare(detected, {r}, frames, 12).reference_hits;
  EXPECT_DOUBLE_EQ(compare(detected, {}, frames, 12).chance_recall, static_cast<double>(hits) / frames);
}

TEST(BoundaryMetrics, EmptySides) {
  const BoundaryAgreement none = compare({}, {5, 50}, 100, 5);
  EXPECT_DOUBLE_EQ(none.precision, 1.0);  // no false detections
  EXPECT_DOUBLE_EQ(none.recall, 0.0);
  EXPECT_DOUBLE_EQ(none.f1, 0.0);
  EXPECT_DOUBLE_EQ(none.chance_recall, 0.0);
  const BoundaryAgreement neither = compare({}, {}, 100, 5);
  EXPECT_DOUBLE_EQ(neither.f1, 1.0);
}

TEST(BoundaryMetrics, RejectsUnorderedOrOutOfRangeBoundaries) {
  EXPECT_THROW(compare({5, 5}, {}, 100, 3), std::invalid_argument);
  EXPECT_THROW(compare({}, {9, 4}, 100, 3), std::invalid_argument);
  EXPECT_THROW(compare({101}, {}, 100, 3), std::invalid_argument);
  EXPECT_THROW(compare({-1}, {}, 100, 3), std::invalid_argument);
  EXPECT_THROW(compare({}, {}, 0, 3), std::invalid_argument);
  EXPECT_NO_THROW(compare({0, 100}, {100}, 100, 3));
}

TEST(BoundaryMetrics, PoolingSumsCountsAcrossStreams) {
  const BoundaryAgreement first = compare({10, 50, 100}, {12, 48, 200}, 300, 5);
  const BoundaryAgreement second = compare({7}, {7, 60}, 100, 5);
  const std::vector<BoundaryAgreement> parts = {first, second};
  const BoundaryAgreement pooled = pool_boundary_agreements(parts);
  EXPECT_EQ(pooled.detected_count, 4);
  EXPECT_EQ(pooled.reference_count, 5);
  EXPECT_EQ(pooled.matched_count, 3);
  EXPECT_DOUBLE_EQ(pooled.precision, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(pooled.recall, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(pooled.f1, 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(pooled.chance_recall, (33.0 + 11.0) / 400.0);
}

// Independent statement of the rule: repeatedly take the closest free pair, ties by
// reference index then detected index (O(n^3), fine for the sizes here).
std::int64_t greedy_oracle(const Boundaries& detected, const Boundaries& reference, std::int64_t tolerance) {
  std::vector<bool> d_free(detected.size(), true), r_free(reference.size(), true);
  std::int64_t matched = 0;
  while (true) {
    std::int64_t best = tolerance + 1;
    std::size_t best_r = 0, best_d = 0;
    for (std::size_t r = 0; r < reference.size(); ++r) {
      for (std::size_t d = 0; d < detected.size(); ++d) {
        const std::int64_t distance = std::abs(detected[d] - reference[r]);
        if (r_free[r] && d_free[d] && distance < best) {
          best = distance;
          best_r = r;
          best_d = d;
        }
      }
    }
    if (best > tolerance) return matched;
    r_free[best_r] = d_free[best_d] = false;
    ++matched;
  }
}

TEST(BoundaryMetrics, MatchingAgreesWithTheOracleOnRandomBoundaries) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    Boundaries detected, reference;
    for (std::int64_t f = 1; f < 1000; ++f) {
      if (rng() % 25 == 0) detected.push_back(f);
      if (rng() % 60 == 0) reference.push_back(f);
    }
    const std::int64_t tolerance = 5 + trial;
    const BoundaryAgreement a = compare(detected, reference, 1000, tolerance);
    EXPECT_EQ(a.matched_count, greedy_oracle(detected, reference, tolerance)) << trial;
    EXPECT_LE(a.matched_count, a.reference_hits);
    EXPECT_LE(a.matched_count, a.detected_count);
    std::int64_t hits = 0;
    for (std::int64_t r : reference) {
      for (std::int64_t d : detected) {
        if (std::abs(d - r) <= tolerance) {
          ++hits;
          break;
        }
      }
    }
    EXPECT_EQ(a.reference_hits, hits);
  }
}

}  // namespace
}  // namespace mv
