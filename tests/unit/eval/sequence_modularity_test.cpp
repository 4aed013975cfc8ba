// Sequence modularity and successor agreement on designed label sequences, computed by hand.

#include <gtest/gtest.h>

#include <vector>

#include "engine/eval/sequence_modularity.hpp"

namespace mv {
namespace {

double q(const std::vector<int>& label, const std::vector<int>& stream_of) {
  return sequence_modularity(label, stream_of);
}

TEST(SequenceModularity, DesignedSequences) {
  // a a b b: 2 of 3 links inside; each cluster holds 3 of the 6 link ends: 2/3 - 1/2.
  EXPECT_DOUBLE_EQ(q({0, 0, 1, 1}, {0, 0, 0, 0}), 2.0 / 3.0 - 0.5);
  // Alternation: no link inside, the most negative value.
  EXPECT_DOUBLE_EQ(q({0, 1, 0, 1}, {0, 0, 0, 0}), -0.5);
  // One cluster: everything inside, and everything expected.
  EXPECT_DOUBLE_EQ(q({3, 3, 3}, {0, 0, 0}), 0.0);
  // A stream break is not a link: a a | b b has two links, both inside.
  EXPECT_DOUBLE_EQ(q({0, 0, 1, 1}, {0, 0, 1, 1}), 0.5);
  // No link at all.
  EXPECT_DOUBLE_EQ(q({0, 1}, {0, 1}), 0.0);
  EXPECT_DOUBLE_EQ(q({}, {}), 0.0);
  // Labels are names only.
  EXPECT_DOUBLE_EQ(q({7, 7, -2, -2, 7}, {0, 0, 0, 0, 0}), q({0, 0, 1, 1, 0}, {0, 0, 0, 0, 0}));
}

TEST(SequenceModularity, SizesMustAgree) { EXPECT_THROW(q({0, 1}, {0}), std::invalid_argument); }

TEST(SuccessorAgreement, DesignedSequences) {
  // Alternation: a is always followed by b and b by a, so the successors' clusters are the
  // clusters themselves, renamed.
  EXPECT_DOUBLE_EQ(successor_agreement(std::vector<int>{0, 1, 0, 1, 0}, std::vector<int>{0, 0, 0, 0, 0}), 1.0);
  // a a b b a: pairs (a, a) (a, b) (b, b) (b, a); every cell of the 2 x 2 table holds one
  // pair: ARI (0 - 2 * 2 / 6) / (2 - 2 * 2 / 6) = -1/2.
  EXPECT_DOUBLE_EQ(successor_agreement(std::vector<int>{0, 0, 1, 1, 0}, std::vector<int>{0, 0, 0, 0, 0}), -0.5);
  // Links stop at a stream break: a b | a b links a to b twice, nothing else.
  EXPECT_DOUBLE_EQ(successor_agreement(std::vector<int>{0, 1, 0, 1}, std::vector<int>{0, 0, 1, 1}), 1.0);
  // All singletons predict nothing; no link, nothing either.
  EXPECT_DOUBLE_EQ(successor_agreement(std::vector<int>{0, 1, 2, 3}, std::vector<int>{0, 0, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(successor_agreement(std::vector<int>{0, 0}, std::vector<int>{0, 1}), 0.0);
  EXPECT_THROW(successor_agreement(std::vector<int>{0, 1}, std::vector<int>{0}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
