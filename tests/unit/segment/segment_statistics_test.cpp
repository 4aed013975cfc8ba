#include "engine/segment/segment_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mv {
namespace {

// Root with position and rotation channels (BVH order Z, Y, X), one child with two rotations.
Motion designed_motion() {
  Motion m;
  Joint root;
  root.name = "Hips";
  root.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                   ChannelType::Zrotation, ChannelType::Yrotation, ChannelType::Xrotation};
  Joint knee;
  knee.name = "Knee";
  knee.parent = 0;
  knee.first_channel = 6;
  knee.channels = {ChannelType::Xrotation, ChannelType::Zrotation};
  m.skeleton.joints = {root, knee};
  m.frames.resize(6, 8);
  for (int f = 0; f < 6; ++f) {
    // x, height, z, roll, yaw, pitch of the root; the knee's X crosses ±180 (wrapped in the file).
    const float knee_x = f < 3 ? 178.0f + f : -180.0f + (f - 2);
    m.frames.row(f) << 100.0f * f, 90.0f + f, -50.0f * f, 2.0f * f, 37.0f * f, -f, knee_x, 10.0f;
  }
  return m;
}

TEST(SegmentStatistics, BodyChannelsLeaveOutWhereTheRootIsAndWhichWayItFaces) {
  EXPECT_EQ(body_channels(designed_motion().skeleton), (std::vector<int>{1, 3, 5, 6, 7}));
}

TEST(SegmentStatistics, MeanAndStandardDeviationOverEachSegmentsFrames) {
  const Motion m = designed_motion();
  const std::vector<int> channels = body_channels(m.skeleton);
  const Eigen::MatrixXd s = segment_statistics(m, channels, {{0, 2, 0}, {2, 6, 0}});
  ASSERT_EQ(s.rows(), 2);
  ASSERT_EQ(s.cols(), 10);
  // Height over frames 0..1: mean 90.5, sd 0.5; over 2..5: mean 93.5, sd sqrt(1.25).
  EXPECT_DOUBLE_EQ(s(0, 0), 90.5);
  EXPECT_DOUBLE_EQ(s(0, 5), 0.5);
  EXPECT_DOUBLE_EQ(s(1, 0), 93.5);
  EXPECT_NEAR(s(1, 5), std::sqrt(1.25), 1e-12);
  // The knee's X unwrapped: 178, 179, 180, 181, 182, 183 (the file says -179, -178, -177).
  EXPECT_DOUBLE_EQ(s(0, 3), 178.5);
  EXPECT_DOUBLE_EQ(s(1, 3), 181.5);
  EXPECT_NEAR(s(1, 8), std::sqrt(1.25), 1e-12);
  // A constant channel has no spread.
  EXPECT_DOUBLE_EQ(s(1, 4), 10.0);
  EXPECT_DOUBLE_EQ(s(1, 9), 0.0);
  EXPECT_EQ(statistics_angle_columns(m.skeleton, channels), (std::vector<std::uint8_t>{0, 1, 1, 1, 1, 0, 1, 1, 1, 1}));
}

TEST(SegmentStatistics, ASegmentOutsideTheStreamIsAnError) {
  const Motion m = designed_motion();
  EXPECT_THROW(segment_statistics(m, body_channels(m.skeleton), {{4, 7, 0}}), std::invalid_argument);
  EXPECT_THROW(segment_statistics(m, {8}, {{0, 2, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
