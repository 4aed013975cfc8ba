#include "engine/segment/segmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "joints.hpp"

namespace mv {
namespace {

Motion two_channel_motion(int n) {
  Motion m;
  test::add_joint(m.skeleton, "root", -1, Eigen::Vector3d::Zero(), test::kRootChannels);
  test::add_joint(m.skeleton, "a", 0, Eigen::Vector3d(0, 10, 0), test::kZxy);
  m.skeleton.joints[1].end_site = Eigen::Vector3d(0, 10, 0);
  m.frames = FrameMatrix::Zero(n, 9);
  for (int f = 0; f < n; ++f) m.frames(f, 6) = static_cast<float>(f % 170 - 85);
  return m;
}

ResolvedProfile profile_a() {
  ResolvedProfile p;
  p.name = "test";
  p.substructures = {{"a", {1}}};
  p.dof_columns = {6, 7, 8};
  return p;
}

TEST(FixedSegments, TileTheStreamAndFoldAShortTail) {
  const std::vector<Segment> s = fixed_segments(1, 100, 30, 30);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].start, 1);
  EXPECT_EQ(s[0].end, 31);
  EXPECT_EQ(s[2].start, 61);
  EXPECT_EQ(s[2].end, 100);  // the 9-frame tail joined the last window
}

TEST(FixedSegments, OverlapStepsByLengthMinusOverlap) {
  const std::vector<Segment> s = fixed_segments(0, 100, 40, 20);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[1].start, 20);
  EXPECT_EQ(s[1].end, 60);
  EXPECT_EQ(s[3].start, 60);
  EXPECT_EQ(s[3].end, 100);
}

TEST(FirstMotionFrame, DetectsAConverterReferencePose) {
  Motion m = two_channel_motion(10);
  m.frames.row(0).setZero();
  m.frames(1, 3) = 0.5f;
  m.frames(1, 6) = 20.0f;  // a jump after frame 0
  EXPECT_EQ(first_motion_frame(m), 1);
  m.frames(0, 3) = 0.001f;  // real capture: root rotation not exactly zero
  EXPECT_EQ(first_motion_frame(m), 0);
  m.frames(0, 3) = 0.0f;
  m.frames(1, 6) = 2.0f;  // continuous with the next frame: motion
  m.frames(0, 6) = 0.0f;
  EXPECT_EQ(first_motion_frame(m), 0);
}

TEST(SegmentSession, DropsUnmovingChannelsAndNormalizes) {
  const Motion m = two_channel_motion(400);
  SegmentOptions o;
  o.method = SegmenterKind::kFixed;
  o.fixed.length_s = 50.0 / 120.0;
  o.normalized_frames = 20;
  const std::vector<Motion> streams = {m};
  const SessionSegmentation s = segment_session(streams, profile_a(), o);
  ASSERT_EQ(s.dof_names.size(), 1u);  // only a.Zrotation moves
  EXPECT_EQ(s.dof_names[0], "a.Zrotation");
  const StreamSegmentation& t = s.streams[0];
  ASSERT_EQ(t.segments.size(), 8u);
  ASSERT_EQ(t.normalized.rows(), 8);
  ASSERT_EQ(t.normalized.cols(), 20);
  // Segment [50, 100) is resampled from frames 50..100 inclusive; the ramp f % 170 - 85
  // is linear there, so samples are exact.
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(t.normalized(1, k), 50 + 50.0 * k / 19 - 85, 1e-4);
}

TEST(SegmentSession, ManualSegmentsAreTakenAsGivenAndChecked) {
  const std::vector<Motion> streams = {two_channel_motion(300)};
  SegmentOptions o;
  o.method = SegmenterKind::kManual;
  const SessionSegmentation s = segment_session(streams, profile_a(), o, {{{0, 120, 0}, {120, 300, 0}}});
  ASSERT_EQ(s.streams[0].segments.size(), 2u);
  EXPECT_EQ(s.streams[0].segments[1].start, 120);
  EXPECT_THROW(segment_session(streams, profile_a(), o, {{{0, 400, 0}}}), std::invalid_argument);
  EXPECT_THROW(segment_session(streams, profile_a(), o, {}), std::invalid_argument);
}

TEST(SegmentSession, UnwrapsBeforeResampling) {
  Motion m = two_channel_motion(200);
  for (int f = 0; f < 200; ++f) {
    const double angle = 150.0 + 0.5 * f;  // crosses 180 at f = 60
    m.frames(f, 6) = static_cast<float>(std::remainder(angle, 360.0));
  }
  SegmentOptions o;
  o.method = SegmenterKind::kManual;
  o.normalized_frames = 11;
  const SessionSegmentation s = segment_session(std::vector<Motion>{m}, profile_a(), o, {{{40, 80, 0}}});
  for (int k = 0; k < 11; ++k) EXPECT_NEAR(s.streams[0].normalized(0, k), 150.0 + 0.5 * (40 + 4 * k), 1e-3);
}

TEST(SegmentOptions, RejectsOutOfRangeValues) {
  SegmentOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.normalized_frames = 2;
  EXPECT_NE(o.Validate().find("normalized_frames = 2"), std::string::npos);
  o = {};
  o.kcs.threshold = -1;
  EXPECT_EQ(o.Validate().rfind("kcs.threshold = -1", 0), 0u);
}

}  // namespace
}  // namespace mv
