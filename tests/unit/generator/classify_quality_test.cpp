// Out-of-sample classification on generated capture: a vocabulary derived from one session,
// the segments of another session (same performer model, new performances) placed in its
// primitive embedding and assigned to primitives. A held-out segment is correct when its
// primitive's exemplars are mostly of the segment's true primitive kind.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "engine/vocab/classify.hpp"
#include "generated_session.hpp"

namespace mv {
namespace {

GeneratorOptions two_sessions() {
  GeneratorOptions o;
  o.sessions = 2;
  o.streams_per_session = 2;
  o.minutes_per_stream = 1.5;
  o.seed = 11;
  return o;
}

/// The true primitive kind most of each derived primitive's exemplars have.
std::vector<int> majority_kind(const std::vector<int>& truth, const std::vector<int>& primitive_of, int primitives) {
  std::vector<std::map<int, int>> count(static_cast<size_t>(primitives));
  for (size_t i = 0; i < truth.size(); ++i) ++count[static_cast<size_t>(primitive_of[i])][truth[i]];
  std::vector<int> kind;
  for (const auto& c : count) {
    kind.push_back(std::max_element(c.begin(), c.end(), [](auto& a, auto& b) { return a.second < b.second; })->first);
  }
  return kind;
}

TEST(ClassifyQuality, HeldOutSegmentsGetThePrimitiveOfTheirKind) {
  const GeneratorOptions options = two_sessions();
  const test::GeneratedSession train = test::segment_generated(options, SegmenterKind::kManual, 0);
  const test::GeneratedSession held_out = test::segment_generated(options, SegmenterKind::kManual, 1);
  VocabularyOptions vo;
  vo.sampling.samples = 10;
  const Vocabulary v = derive_vocabulary(train.set, vo);
  const std::vector<int> kind = majority_kind(train.primitive, v.primitive_of, v.primitive_count);
  const EmbeddingExtension extension = primitive_extension(train.set, v.embedding1, vo);

  int correct = 0, total = 0, exemplar_correct = 0;
  double confidence_right = 0, confidence_wrong = 0;
  Eigen::Index row = 0;
  for (const StreamSegmentation& stream : held_out.segmentation.streams) {
    // One take at a time: its segments are one sequence.
    const Eigen::Index m = stream.normalized.rows();
    const PointMatrix take = stream.normalized.cast<double>();
    const std::vector<PrimitiveAssignment> assigned =
        classify_segments(extension, v.primitive_of, v.primitive_count, take, {.k = 8, .c_ctn = 100.0});
    ASSERT_EQ(static_cast<Eigen::Index>(assigned.size()), m);
    for (Eigen::Index t = 0; t < m; ++t, ++row) {
      const PrimitiveAssignment& a = assigned[static_cast<size_t>(t)];
      const int truth = held_out.primitive[static_cast<size_t>(row)];
      const bool right = kind[static_cast<size_t>(a.primitive)] == truth;
      correct += right;
      (right ? confidence_right : confidence_wrong) += a.confidence;
      // For comparison: the primitive of the nearest exemplar in input space.
      exemplar_correct += kind[static_cast<size_t>(v.primitive_of[static_cast<size_t>(a.placement.nearest)])] == truth;
      ++total;
      EXPECT_GE(a.confidence, 0.0);
      EXPECT_LE(a.confidence, 1.0);
    }
  }
  const double accuracy = static_cast<double>(correct) / total;
  std::printf(
      "[ classify ] %d held-out segments into %d primitives (%ld training segments): %.3f correct "
      "(nearest exemplar in input space: %.3f); mean confidence %.3f right, %.3f wrong\n",
      total, v.primitive_count, static_cast<long>(train.set.vectors.rows()), accuracy,
      static_cast<double>(exemplar_correct) / total, confidence_right / std::max(1, correct),
      confidence_wrong / std::max(1, total - correct));
  EXPECT_GT(total, 100);
  EXPECT_GE(accuracy, 0.95);
}

TEST(ClassifyQuality, TrainingSegmentsGetTheirOwnPrimitive) {
  const GeneratorOptions options = two_sessions();
  const test::GeneratedSession train = test::segment_generated(options, SegmenterKind::kManual, 0);
  VocabularyOptions vo;
  vo.sampling.samples = 10;
  const Vocabulary v = derive_vocabulary(train.set, vo);
  const EmbeddingExtension extension = primitive_extension(train.set, v.embedding1, vo);
  // The first take again, as a new take: every segment lands on itself.
  const Eigen::Index m = train.segmentation.streams[0].normalized.rows();
  const std::vector<PrimitiveAssignment> assigned =
      classify_segments(extension, v.primitive_of, v.primitive_count,
                        train.segmentation.streams[0].normalized.cast<double>(), {.k = 8, .c_ctn = 100.0});
  const double extent = v.embedding1.cwiseAbs().maxCoeff();
  for (Eigen::Index t = 0; t < m; ++t) {
    const PrimitiveAssignment& a = assigned[static_cast<size_t>(t)];
    EXPECT_EQ(a.placement.nearest, t);
    EXPECT_EQ(a.primitive, v.primitive_of[static_cast<size_t>(t)]) << t;
    EXPECT_LT(a.distance, 1e-6 * extent) << t;
  }
}

}  // namespace
}  // namespace mv
