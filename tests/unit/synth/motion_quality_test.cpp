// Frame steps, foot sliding and planted feet on designed figures whose answers are known.

#include "engine/synth/motion_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/skeleton/forward_kinematics.hpp"
#include "joints.hpp"

namespace mv {
namespace {

// A root 10 units up with one leg: a "LeftFoot" hanging 10 below it (its End Site on the
// floor at y = 0) and a head above. The root glides along x at `speed` units/s; from frame
// `lift` on, the foot is 5 units up (off the floor). 30 frames at 30 Hz.
Motion gliding(double speed, int lift) {
  Motion m;
  test::add_joint(m.skeleton, "Hips", -1, Eigen::Vector3d::Zero(), test::kRootChannels);
  const int foot = test::add_joint(m.skeleton, "LeftFoot", 0, Eigen::Vector3d(0, -5, 0), test::kZxy);
  m.skeleton.joints[static_cast<std::size_t>(foot)].end_site = Eigen::Vector3d(0, -5, 0);
  const int head = test::add_joint(m.skeleton, "Head", 0, Eigen::Vector3d(0, 6, 0), {});
  m.skeleton.joints[static_cast<std::size_t>(head)].end_site = Eigen::Vector3d(0, 1, 0);
  m.frame_time_s = 1.0 / 30.0;
  m.frames = FrameMatrix::Zero(30, m.skeleton.channel_count());
  for (int f = 0; f < 30; ++f) {
    m.frames(f, 0) = static_cast<float>(speed * f * m.frame_time_s);
    m.frames(f, 1) = f < lift ? 10.0f : 15.0f;
  }
  return m;
}

TEST(FootSliding, IsTheSpeedOfAFootOnTheFloorInFigureHeights) {
  const Motion m = gliding(3.0, 30);
  const FootSliding s = foot_sliding(m);
  EXPECT_EQ(s.contacts, 29);
  EXPECT_NEAR(s.speed, 3.0, 1e-4);
  EXPECT_NEAR(s.heights_per_s, 3.0 / 17.0, 1e-5);  // floor 0 to head end site 17
  // Off the floor it does not count.
  EXPECT_EQ(foot_sliding(gliding(3.0, 10)).contacts, 9);
}

TEST(PlantFeet, HoldsAFootOnTheFloorStillAndLetsALiftedOneGo) {
  Motion m = gliding(3.0, 10);
  plant_feet(m);
  const int foot[] = {1};
  JointPositionsOptions options;
  options.use_end_sites = true;
  const Eigen::MatrixXd p = joint_positions(m, foot, options);
  for (int f = 1; f < 10; ++f) EXPECT_NEAR(p(f, 0), p(0, 0), 1e-5) << "frame " << f;  // planted
  // Lifted (from frame 10), the figure glides on at 3 units/s from where the stance left it.
  for (int f = 11; f < 30; ++f) EXPECT_NEAR(p(f, 0) - p(f - 1, 0), 0.1, 1e-5) << "frame " << f;
  EXPECT_FLOAT_EQ(m.frames(29, 1), 15.0f);  // heights untouched
  EXPECT_EQ(foot_sliding(m).speed, 0.0);
}

TEST(FrameSteps, TurnsAreAnglesOfTheJointsRotations) {
  Motion m = gliding(0.0, 30);
  m.frames(1, 6) = 30.0f;   // the foot turns 30 degrees about Z between frames 0 and 1
  m.frames(2, 6) = 390.0f;  // the same rotation, a whole turn on: no step
  const FrameSteps s = frame_steps(m);
  ASSERT_EQ(s.max_turn_deg.size(), 29);
  EXPECT_NEAR(s.max_turn_deg[0], 30.0, 1e-4);
  EXPECT_NEAR(s.turn_rms_deg[0], 30.0 / std::sqrt(2.0), 1e-4);  // two rotating joints: hips and foot
  EXPECT_NEAR(s.max_turn_deg[1], 0.0, 1e-3);
  EXPECT_NEAR(s.channel_rms_deg[1], 0.0, 1e-3);  // wrapped channel difference
}

}  // namespace
}  // namespace mv
