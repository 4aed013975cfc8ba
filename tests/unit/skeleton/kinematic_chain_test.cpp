// The compiled chain must give exactly (bit for bit) the poses of the general forward
// kinematics, on the real takes of all three conventions (BVH with identity axes, ASF/AMC
// with fixed axes), for wanted sets that leave some joints' rotations unused.

#include <gtest/gtest.h>

#include <span>
#include <string>
#include <vector>

#include "engine/skeleton/forward_kinematics.hpp"
#include "engine/skeleton/kinematic_chain.hpp"
#include "io/motion/motion_file.hpp"

namespace mv {
namespace {

const std::string kSample = MV_SAMPLE_DATA_DIR;

void expect_same_poses(const Motion& motion, const std::vector<int>& wanted, const std::vector<int>& end_sites,
                       bool in_root_frame) {
  const Skeleton& skeleton = motion.skeleton;
  std::vector<int> targets = wanted;
  targets.insert(targets.end(), end_sites.begin(), end_sites.end());
  const std::vector<int> joints = joints_with_ancestors(skeleton, targets);
  KinematicChain chain(skeleton, wanted, end_sites, in_root_frame);
  Pose pose;
  int compared = 0;
  for (int f = 0; f < motion.frame_count(); f += 7) {
    const std::span<const float> frame(motion.frames.row(f).data(), static_cast<std::size_t>(skeleton.channel_count()));
    forward_kinematics(skeleton, frame, joints, in_root_frame, pose);
    chain.pose(frame.data());
    for (int j : wanted) {
      ASSERT_EQ(chain.position(j), pose.position[j]) << skeleton.joints[j].name << " frame " << f;
      ++compared;
    }
    for (int j : end_sites) {
      ASSERT_EQ(chain.end_site(j), pose.end_site[j]) << skeleton.joints[j].name << " End Site, frame " << f;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

void check_file(const Motion& motion) {
  const Skeleton& skeleton = motion.skeleton;
  std::vector<int> every_other;  // some leaves among them: their own rotation is unused
  std::vector<int> leaves_with_end_sites;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (j % 2 == 1) every_other.push_back(j);
    if (skeleton.joints[j].end_site) leaves_with_end_sites.push_back(j);
  }
  ASSERT_FALSE(leaves_with_end_sites.empty());
  for (bool in_root_frame : {true, false}) {
    SCOPED_TRACE(in_root_frame ? "root frame" : "world frame");
    expect_same_poses(motion, every_other, {}, in_root_frame);
    expect_same_poses(motion, {}, leaves_with_end_sites, in_root_frame);
    // A joint without an End Site asked for its End Site: the joint itself.
    expect_same_poses(motion, every_other, {0, skeleton.joint_count() - 1}, in_root_frame);
  }
}

TEST(KinematicChain, MatchesForwardKinematicsOnMotionBuilderBvh) {
  check_file(io::read_motion_file(kSample + "/cmu-13_26.bvh"));
}

TEST(KinematicChain, MatchesForwardKinematicsOnBvh) {
  check_file(io::read_motion_file(kSample + "/05_01.bvh"));
  check_file(io::read_motion_file(kSample + "/14_07.bvh"));
}

TEST(KinematicChain, MatchesForwardKinematicsOnAsfAmc) {
  const Motion motion = io::read_motion_file(kSample + "/86_01.amc", kSample + "/86.asf");
  bool has_axis = false;
  for (const Joint& joint : motion.skeleton.joints) has_axis |= joint.axis != Eigen::Matrix3d::Identity();
  ASSERT_TRUE(has_axis);  // the fixed-axis path is exercised
  check_file(motion);
}

TEST(KinematicChain, RejectsABadJointIndex) {
  const Motion motion = io::read_motion_file(kSample + "/cmu-13_26.bvh");
  const std::vector<int> bad{motion.skeleton.joint_count()};
  EXPECT_THROW(KinematicChain(motion.skeleton, bad, {}, true), std::invalid_argument);
}

}  // namespace
}  // namespace mv
