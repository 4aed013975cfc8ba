#include "engine/manifold/sequences.hpp"

#include <gtest/gtest.h>

namespace mv {
namespace {

TEST(SequenceLayout, SequencesAndSuccessors) {
  const SequenceLayout layout(7, {0, 3, 6});
  EXPECT_EQ(layout.sequence_count(), 3);
  EXPECT_EQ(layout.starts(), (std::vector<Eigen::Index>{0, 3, 6}));
  EXPECT_EQ(layout.sequence_end(1), 6);
  EXPECT_EQ(layout.sequence_of(2), 0);
  EXPECT_EQ(layout.sequence_of(3), 1);
  EXPECT_EQ(layout.sequence_of(6), 2);
  EXPECT_TRUE(layout.has_successor(1));
  EXPECT_FALSE(layout.has_successor(2));  // 3 starts a new sequence
  EXPECT_FALSE(layout.has_successor(6));  // last point
  EXPECT_EQ(SequenceLayout(4).sequence_count(), 1);
}

TEST(SequenceLayout, RejectsBadBreaks) {
  EXPECT_THROW(SequenceLayout(5, {5}), std::invalid_argument);
  EXPECT_THROW(SequenceLayout(5, {-1}), std::invalid_argument);
  EXPECT_THROW(SequenceLayout(5, {3, 2}), std::invalid_argument);
  EXPECT_THROW(SequenceLayout(5, {2, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
