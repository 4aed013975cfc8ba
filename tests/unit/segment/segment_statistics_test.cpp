#include "engine/segment/segment_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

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

TEST(SegmentStatistics, BodyChannelsLeaveOutWhereTheRootIsAndItsEulerAngles) {
  const Motion m = designed_motion();
  EXPECT_EQ(body_channels(m.skeleton), (std::vector<int>{1, 6, 7}));
  EXPECT_EQ(statistic_names(m.skeleton, body_channels(m.skeleton)),
            (std::vector<std::string>{"Hips.Yposition", "Knee.Xrotation", "Knee.Zrotation", "up.x", "up.y", "up.z"}));
}

TEST(SegmentStatistics, MeanAndStandardDeviationOverEachSegmentsFrames) {
  const Motion m = designed_motion();
  const std::vector<int> channels = body_channels(m.skeleton);
  const Eigen::MatrixXd s = segment_statistics(m, channels, {{0, 2, 0}, {2, 6, 0}});
  ASSERT_EQ(s.rows(), 2);
  ASSERT_EQ(s.cols(), 12);  // height, knee X, knee Z, up x/y/z; means then deviations
  // Height over frames 0..1: mean 90.5, sd 0.5; over 2..5: mean 93.5, sd sqrt(1.25).
  EXPECT_DOUBLE_EQ(s(0, 0), 90.5);
  EXPECT_DOUBLE_EQ(s(0, 6), 0.5);
  EXPECT_DOUBLE_EQ(s(1, 0), 93.5);
  EXPECT_NEAR(s(1, 6), std::sqrt(1.25), 1e-12);
  // The knee's X unwrapped: 178, 179, 180, 181, 182, 183 (the file says -179, -178, -177).
  EXPECT_DOUBLE_EQ(s(0, 1), 178.5);
  EXPECT_DOUBLE_EQ(s(1, 1), 181.5);
  EXPECT_NEAR(s(1, 7), std::sqrt(1.25), 1e-12);
  // A constant channel has no spread.
  EXPECT_DOUBLE_EQ(s(1, 2), 10.0);
  EXPECT_DOUBLE_EQ(s(1, 8), 0.0);
  EXPECT_EQ(statistics_angle_columns(m.skeleton, channels),
            (std::vector<std::uint8_t>{0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0}));
}

TEST(SegmentStatistics, TheUpVectorIgnoresHeadingAndFollowsTilt) {
  Motion m = designed_motion();
  m.frames.setZero();
  m.frames(1, 4) = 123.0f;  // frame 1: turned to another heading (yaw only)
  m.frames(2, 4) = -75.0f;  // frame 2: another heading
  m.frames(3, 5) = 90.0f;   // frame 3: pitched forward a quarter turn about X
  const Eigen::MatrixXd s = segment_statistics(m, body_channels(m.skeleton), {{0, 3, 0}, {3, 4, 0}});
  // Whatever the heading, the world's up is the root's up: (0, 1, 0) with no spread.
  EXPECT_NEAR(s(0, 3), 0.0, 1e-12);
  EXPECT_NEAR(s(0, 4), 1.0, 1e-12);
  EXPECT_NEAR(s(0, 5), 0.0, 1e-12);
  for (int c = 9; c < 12; ++c) EXPECT_NEAR(s(0, c), 0.0, 1e-7) << c;
  // Rx(90°): the world's up lies along the root's -z.
  EXPECT_NEAR(s(1, 3), 0.0, 1e-12);
  EXPECT_NEAR(s(1, 4), 0.0, 1e-12);
  EXPECT_NEAR(s(1, 5), -1.0, 1e-12);
}

TEST(SegmentStatistics, ASegmentOutsideTheStreamIsAnError) {
  const Motion m = designed_motion();
  EXPECT_THROW(segment_statistics(m, body_channels(m.skeleton), {{4, 7, 0}}), std::invalid_argument);
  EXPECT_THROW(segment_statistics(m, {8}, {{0, 2, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace mv
