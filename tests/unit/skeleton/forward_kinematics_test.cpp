// Forward kinematics: hand-computed poses of a three-joint arm (each elbow axis, rotation
// order, root motion, End Sites, position channels, a fixed axis), then invariants on the
// real CMU takes: rest pose = cumulative offsets, bone lengths constant, and plausibility
// checks that a transposed local rotation (which keeps every length) fails.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/bvh.hpp"

namespace mv {
namespace {

// shoulder (root, channels Z X Y after the positions) -> elbow (2 along x) -> hand (3 along
// x) -> End Site (1 along y). Columns: 0-2 position, 3-5 shoulder, 6-8 elbow, 9-11 hand.
const std::string kArm =
    "HIERARCHY\n"
    "ROOT shoulder\n{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT elbow\n  {\n"
    "    OFFSET 2 0 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    JOINT hand\n    {\n"
    "      OFFSET 3 0 0\n"
    "      CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "      End Site\n      {\n        OFFSET 0 1 0\n      }\n"
    "    }\n  }\n}\n"
    "MOTION\nFrames: 1\nFrame Time: 0.01\n"
    "0 0 0 0 0 0 0 0 0 0 0 0\n";

constexpr int kShoulder = 0;
constexpr int kElbow = 1;
constexpr int kHand = 2;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct ArmPose {
  Eigen::Vector3d elbow;
  Eigen::Vector3d hand;
  Eigen::Vector3d tip;  // the hand's End Site
};

ArmPose arm_pose(const Skeleton& skeleton, const std::vector<float>& frame) {
  Pose pose;
  forward_kinematics(skeleton, frame, pose);
  EXPECT_EQ(pose.position[kShoulder], Eigen::Vector3d(frame[0], frame[1], frame[2]));
  EXPECT_EQ(pose.end_site[kShoulder], pose.position[kShoulder]);  // no End Site: the joint itself
  return {pose.position[kElbow], pose.position[kHand], pose.end_site[kHand]};
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-12)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

/// Columns of the arm frame: shoulder Z X Y at 3-5, elbow Z X Y at 6-8.
std::vector<float> arm_frame(std::initializer_list<std::pair<int, float>> values) {
  std::vector<float> frame(12, 0.0f);
  for (const auto& [column, value] : values) frame[column] = value;
  return frame;
}

TEST(ForwardKinematics, RestPoseOfTheArm) {
  const Skeleton arm = io::parse_bvh(kArm, "arm.bvh").skeleton;
  const ArmPose pose = arm_pose(arm, arm_frame({}));
  expect_near(pose.elbow, {2, 0, 0});
  expect_near(pose.hand, {5, 0, 0});
  expect_near(pose.tip, {5, 1, 0});
}

TEST(ForwardKinematics, ElbowBentNinetyDegreesAboutEachAxis) {
  const Skeleton arm = io::parse_bvh(kArm, "arm.bvh").skeleton;
  // Rz(90) takes x to y and y to -x.
  ArmPose pose = arm_pose(arm, arm_frame({{6, 90.0f}}));
  expect_near(pose.elbow, {2, 0, 0});
  expect_near(pose.hand, {2, 3, 0});
  expect_near(pose.tip, {1, 3, 0});
  // Rx(90) leaves the forearm (along x) alone and takes the End Site's y to z.
  pose = arm_pose(arm, arm_frame({{7, 90.0f}}));
  expect_near(pose.hand, {5, 0, 0});
  expect_near(pose.tip, {5, 0, 1});
  // Ry(90) takes x to -z and leaves y alone.
  pose = arm_pose(arm, arm_frame({{8, 90.0f}}));
  expect_near(pose.hand, {2, 0, -3});
  expect_near(pose.tip, {2, 1, -3});
  // Shoulder and elbow both Rz(90): the forearm points along -x.
  pose = arm_pose(arm, arm_frame({{3, 90.0f}, {6, 90.0f}}));
  expect_near(pose.elbow, {0, 2, 0});
  expect_near(pose.hand, {-3, 2, 0});
  expect_near(pose.tip, {-3, 1, 0});
}

TEST(ForwardKinematics, RotationOrderMatters) {
  // The same angles, Z = X = Y = 90, at the shoulder.
  // ZXY: R = Rz Rx Ry; R x = Rz Rx (0,0,-1) = Rz (0,1,0) = -x, and R y = Rz Rx y = Rz z = z.
  const Skeleton zxy = io::parse_bvh(kArm, "zxy.bvh").skeleton;
  ArmPose pose = arm_pose(zxy, arm_frame({{3, 90.0f}, {4, 90.0f}, {5, 90.0f}}));
  expect_near(pose.elbow, {-2, 0, 0});
  expect_near(pose.hand, {-5, 0, 0});
  expect_near(pose.tip, {-5, 0, 1});
  // XYZ: R = Rx Ry Rz; R x = Rx Ry y = Rx y = z, and R y = Rx Ry (-x) = Rx z = -y.
  const Skeleton xyz = io::parse_bvh(replaced(kArm, "Zposition Zrotation Xrotation Yrotation",
                                              "Zposition Xrotation Yrotation Zrotation"),
                                     "xyz.bvh")
                           .skeleton;
  pose = arm_pose(xyz, arm_frame({{3, 90.0f}, {4, 90.0f}, {5, 90.0f}}));
  expect_near(pose.elbow, {0, 0, 2});
  expect_near(pose.hand, {0, 0, 5});
  expect_near(pose.tip, {0, -1, 5});
}

TEST(ForwardKinematics, RootTranslationAndRotation) {
  const Skeleton arm = io::parse_bvh(kArm, "arm.bvh").skeleton;
  // Root at (10, 20, 30) turned Ry(90): the arm points along -z.
  const ArmPose pose = arm_pose(arm, arm_frame({{0, 10.0f}, {1, 20.0f}, {2, 30.0f}, {5, 90.0f}}));
  expect_near(pose.elbow, {10, 20, 28});
  expect_near(pose.hand, {10, 20, 25});
  expect_near(pose.tip, {10, 21, 25});
  Pose full;
  forward_kinematics(arm, arm_frame({{5, 90.0f}}), full);
  Eigen::Matrix3d ry;
  ry << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  EXPECT_LT((full.rotation[kHand] - ry).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ForwardKinematics, PositionChannelsOfANonRootJointMoveItInItsParentsFrame) {
  const Skeleton arm = io::parse_bvh(replaced(replaced(kArm, "CHANNELS 3 Zrotation Xrotation Yrotation",
                                                       "CHANNELS 4 Xposition Zrotation Xrotation Yrotation"),
                                              "0 0 0 0 0 0 0 0 0 0 0 0", "0 0 0 0 0 0 0 0 0 0 0 0 0"),
                                     "slide.bvh")
                           .skeleton;
  Pose pose;
  std::vector<float> frame(13, 0.0f);
  frame[3] = 90.0f;  // shoulder Rz(90)
  frame[6] = 1.0f;   // elbow slides 1 along its parent's x
  forward_kinematics(arm, frame, pose);
  expect_near(pose.position[kElbow], {0, 3, 0});
  expect_near(pose.position[kHand], {0, 6, 0});
}

TEST(ForwardKinematics, FixedAxisConjugatesTheChannelRotation) {
  // C = Rz(90), R = Rx(90): C R C^T turns 90 about C x = y, i.e. Ry(90).
  Skeleton arm = io::parse_bvh(kArm, "arm.bvh").skeleton;
  arm.joints[kElbow].axis << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const ArmPose pose = arm_pose(arm, arm_frame({{7, 90.0f}}));
  expect_near(pose.hand, {2, 0, -3});
  expect_near(pose.tip, {2, 1, -3});
}

TEST(ForwardKinematics, RejectsAFrameOfTheWrongWidth) {
  const Skeleton arm = io::parse_bvh(kArm, "arm.bvh").skeleton;
  Pose pose;
  const std::vector<float> short_frame(11, 0.0f);
  EXPECT_THROW(forward_kinematics(arm, short_frame, pose), std::invalid_argument);
}

// ---------------------------------------------------------------- real takes

Motion sample(const std::string& name) { return io::read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/" + name); }

std::vector<int> all_joints(const Skeleton& skeleton) {
  std::vector<int> joints(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) joints[j] = j;
  return joints;
}

Eigen::Vector3d at(const Eigen::MatrixXd& positions, int frame, int joint) {
  return positions.block<1, 3>(frame, 3 * joint).transpose();
}

class RealTake : public ::testing::TestWithParam<const char*> {};

TEST_P(RealTake, RestPoseIsTheCumulativeOffsets) {
  Motion motion = sample(GetParam());
  motion.frames = FrameMatrix::Zero(1, motion.skeleton.channel_count());
  const std::vector<int> joints = all_joints(motion.skeleton);
  const Eigen::MatrixXd positions = joint_positions(motion, joints);
  const Eigen::MatrixXd tips = joint_positions(motion, joints, {.in_root_frame = false, .use_end_sites = true});
  for (int j = 0; j < motion.skeleton.joint_count(); ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = j; k >= 0; k = motion.skeleton.joints[k].parent) sum += motion.skeleton.joints[k].offset;
    EXPECT_LT((at(positions, 0, j) - sum).cwiseAbs().maxCoeff(), 1e-12) << motion.skeleton.joints[j].name;
    const Eigen::Vector3d tip = sum + motion.skeleton.joints[j].end_site.value_or(Eigen::Vector3d::Zero());
    EXPECT_LT((at(tips, 0, j) - tip).cwiseAbs().maxCoeff(), 1e-12) << motion.skeleton.joints[j].name;
  }
}

TEST_P(RealTake, BoneLengthsAreConstantOverAllFrames) {
  const Motion motion = sample(GetParam());
  const std::vector<int> joints = all_joints(motion.skeleton);
  const Eigen::MatrixXd positions = joint_positions(motion, joints);
  const Eigen::MatrixXd tips = joint_positions(motion, joints, {.in_root_frame = false, .use_end_sites = true});
  double worst = 0.0;
  for (int j = 1; j < motion.skeleton.joint_count(); ++j) {
    const Joint& joint = motion.skeleton.joints[j];
    ASSERT_EQ(joint.channels.size(), 3u);  // rotations only: the bone is the offset
    const double length = joint.offset.norm();
    const double tip_length = joint.end_site.value_or(Eigen::Vector3d::Zero()).norm();
    for (int f = 0; f < motion.frame_count(); ++f) {
      const double bone = (at(positions, f, j) - at(positions, f, joint.parent)).norm();
      const double tip = (at(tips, f, j) - at(positions, f, j)).norm();
      worst = std::max({worst, std::abs(bone - length) / std::max(length, 1e-9),
                        std::abs(tip - tip_length) / std::max(tip_length, 1e-9)});
      if (length == 0.0) {
        ASSERT_EQ(bone, 0.0);
      }
    }
  }
  EXPECT_LT(worst, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Cmu, RealTake, ::testing::Values("14_07.bvh", "05_01.bvh", "cmu-13_26.bvh"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

// ---- plausibility, shown to catch a transposed local rotation

/// World positions [n_frames, 3 * n_joints] by a second, serial forward-kinematics loop
/// written here; with `transpose_local` each local rotation is replaced by its transpose
/// (the classic row/column-vector mistake, which keeps every bone length).
Eigen::MatrixXd test_positions(const Motion& motion, bool transpose_local) {
  const Skeleton& skeleton = motion.skeleton;
  const int n = skeleton.joint_count();
  Eigen::MatrixXd out(motion.frame_count(), 3 * n);
  std::vector<Eigen::Matrix3d> global(n);
  std::vector<Eigen::Vector3d> position(n);
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::span<const float> row(motion.frames.row(f).data(), motion.frames.cols());
    for (int j = 0; j < n; ++j) {
      const Joint& joint = skeleton.joints[j];
      Eigen::Vector3d translation = joint.offset;
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        if (!is_rotation(joint.channels[c]))
          translation[channel_axis(joint.channels[c])] += row[joint.first_channel + c];
      }
      Eigen::Matrix3d local = local_rotation(joint, row);
      if (transpose_local) local.transposeInPlace();
      if (joint.parent < 0) {
        global[j] = local;
        position[j] = translation;
      } else {
        global[j] = global[joint.parent] * local;
        position[j] = position[joint.parent] + global[joint.parent] * translation;
      }
      out.block<1, 3>(f, 3 * j) = position[j].transpose();
    }
  }
  return out;
}

/// Fraction of frames (after the static reference frame 0) with the head above the hip (+y).
double fraction_head_above_hip(const Motion& motion, const Eigen::MatrixXd& positions) {
  const int head = motion.skeleton.find_joint("head");
  const int hip = motion.skeleton.find_joint("hip");
  int above = 0;
  for (int f = 1; f < motion.frame_count(); ++f)
    above += at(positions, f, head).y() > at(positions, f, hip).y() ? 1 : 0;
  return static_cast<double>(above) / (motion.frame_count() - 1);
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/// Speed of `joint` at frames [lag, n) from its displacement over the last `lag` frames,
/// starting after the static reference frame 0. Single-frame differences at 120 Hz are
/// dominated by marker jitter; 0.1 s displacements are not.
std::vector<double> speeds(const Motion& motion, const Eigen::MatrixXd& positions, int joint, int lag) {
  std::vector<double> out;
  for (int f = 1 + lag; f < motion.frame_count(); ++f) {
    out.push_back((at(positions, f, joint) - at(positions, f - lag, joint)).norm() / (lag * motion.frame_time_s));
  }
  return out;
}

constexpr int kSpeedLag = 12;  // 0.1 s at 120 Hz

/// Median over frames of the slower foot's speed, divided by the median root speed.
double slower_foot_to_root_speed(const Motion& motion, const Eigen::MatrixXd& positions) {
  const std::vector<double> left = speeds(motion, positions, motion.skeleton.find_joint("lFoot"), kSpeedLag);
  const std::vector<double> right = speeds(motion, positions, motion.skeleton.find_joint("rFoot"), kSpeedLag);
  std::vector<double> slower(left.size());
  for (std::size_t f = 0; f < left.size(); ++f) slower[f] = std::min(left[f], right[f]);
  return median(slower) / median(speeds(motion, positions, motion.skeleton.find_joint("hip"), kSpeedLag));
}

constexpr double kHeadAboveHipAtLeast = 0.99;
// Measured: 0.16 with the library's forward kinematics, 1.37 with transposed local rotations.
constexpr double kSlowerFootRatioBelow = 0.3;

TEST(ForwardKinematicsPlausibility, TestLoopAgreesWithTheLibrary) {
  const Motion motion = sample("05_01.bvh");
  const Eigen::MatrixXd library = joint_positions(motion, all_joints(motion.skeleton));
  EXPECT_LT((test_positions(motion, false) - library).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ForwardKinematicsPlausibility, HeadIsAboveTheHipWhileJumpingAndReaching) {
  const Motion motion = sample("14_07.bvh");
  const double fraction = fraction_head_above_hip(motion, joint_positions(motion, all_joints(motion.skeleton)));
  RecordProperty("head_above_hip_fraction", std::to_string(fraction));
  EXPECT_GT(fraction, kHeadAboveHipAtLeast);
}

TEST(ForwardKinematicsPlausibility, SlowerFootIsNearlyStillWhileWalking) {
  const Motion motion = sample("05_01.bvh");
  const Eigen::MatrixXd positions = joint_positions(motion, all_joints(motion.skeleton));
  // The take is a walk: the root moves (more than 30 units/s).
  EXPECT_GT(median(speeds(motion, positions, motion.skeleton.find_joint("hip"), kSpeedLag)), 30.0);
  const double ratio = slower_foot_to_root_speed(motion, positions);
  RecordProperty("slower_foot_to_root_speed", std::to_string(ratio));
  EXPECT_LT(ratio, kSlowerFootRatioBelow);
}

TEST(ForwardKinematicsPlausibility, ATransposedRotationFailsTheChecks) {
  const Motion jump = sample("14_07.bvh");
  const Motion walk = sample("05_01.bvh");
  const double fraction = fraction_head_above_hip(jump, test_positions(jump, true));
  const double ratio = slower_foot_to_root_speed(walk, test_positions(walk, true));
  RecordProperty("transposed_head_above_hip_fraction", std::to_string(fraction));
  RecordProperty("transposed_slower_foot_to_root_speed", std::to_string(ratio));
  EXPECT_TRUE(fraction <= kHeadAboveHipAtLeast || ratio >= kSlowerFootRatioBelow)
      << "head above hip " << fraction << ", slower foot / root speed " << ratio;
  // The walk check is the one that bites: with transposed leg rotations the stance foot
  // slides faster than the root. (The head stays above the hip: the trunk's rotations are
  // small and the root's heading, a turn about y, stays a turn about y when transposed.)
  EXPECT_GT(ratio, 3 * kSlowerFootRatioBelow);
}

}  // namespace
}  // namespace mv
