// Every take gets a vocabulary: a take with a handful of segments embeds in as many
// dimensions as its points allow, and one or two segments form one primitive and one behavior.
#include <gtest/gtest.h>

#include "engine/vocab/vocabulary.hpp"

namespace mv {
namespace {

SegmentSet few_segments(int n) {
  SegmentSet s;
  s.normalized_frames = 4;
  s.vectors.resize(n, 4 * 3);
  s.statistics.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < s.vectors.cols(); ++c) s.vectors(i, c) = static_cast<float>((i + 1) * (c % 3) + 0.1 * c * i);
    for (int c = 0; c < 4; ++c) s.statistics(i, c) = 10.0 * i * (c + 1) + c;
  }
  s.statistic_is_angle = {1, 1, 0, 0};
  s.stream_of.assign(static_cast<std::size_t>(n), 0);
  s.durations_s.assign(static_cast<std::size_t>(n), 0.7);
  return s;
}

class ShortTake : public ::testing::TestWithParam<BehaviorGrouping> {};

TEST_P(ShortTake, FourSegmentsEmbedInTwoDimensions) {
  VocabularyOptions o;
  o.behavior_grouping = GetParam();
  o.sampling.samples = 3;
  const Vocabulary v = derive_vocabulary(few_segments(4), o);  // 3 dims asked, MDS gives N - 2
  EXPECT_EQ(v.embedding1.rows(), 4);
  EXPECT_EQ(v.embedding1.cols(), 2);
  EXPECT_EQ(v.primitive_of.size(), 4u);
  EXPECT_GE(v.behavior_count, 1);
}

TEST_P(ShortTake, OneOrTwoSegmentsAreOnePrimitiveAndOneBehavior) {
  VocabularyOptions o;
  o.behavior_grouping = GetParam();
  o.sampling.samples = 3;
  for (const int n : {1, 2}) {
    const Vocabulary v = derive_vocabulary(few_segments(n), o);
    EXPECT_EQ(v.primitive_count, 1) << n;
    EXPECT_EQ(v.behavior_count, 1) << n;
    EXPECT_EQ(v.primitive_of, std::vector<int>(static_cast<std::size_t>(n), 0));
    EXPECT_NE(v.primitive_summary.message.find("too few"), std::string::npos) << v.primitive_summary.message;
    ASSERT_EQ(v.primitives.size(), 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Groupings, ShortTake,
                         ::testing::Values(BehaviorGrouping::second_pass, BehaviorGrouping::transitions,
                                           BehaviorGrouping::regimes),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace mv
