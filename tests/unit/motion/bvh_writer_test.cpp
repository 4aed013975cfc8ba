// BVH writer: exact layout on a designed motion, read -> write -> read identity on the real
// files, Euler re-expression of non-identity axes checked through forward kinematics,
// matrix -> Euler in all six orders, and the crash-safe file write.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/skeleton/forward_kinematics.hpp"
#include "io/motion/asf_amc.hpp"
#include "io/motion/bvh.hpp"
#include "engine/skeleton/euler_angles.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {
namespace {

namespace fs = std::filesystem;
using mv::RotationOrder;

const std::vector<RotationOrder> kAllOrders = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

ChannelType rotation_channel(int axis) { return static_cast<ChannelType>(3 + axis); }

/// Rotation of three float angles composed in `order`, by the engine's channel_rotation
/// (the convention the writer must match, computed independently of the Euler code).
Eigen::Matrix3d compose(const RotationOrder& order, const std::array<float, 3>& angles) {
  Joint joint;
  for (int axis : order) joint.channels.push_back(rotation_channel(axis));
  return channel_rotation(joint, angles);
}

Eigen::Matrix3d random_rotation(std::mt19937& random) {
  std::normal_distribution<double> normal;
  Eigen::Vector4d q(normal(random), normal(random), normal(random), normal(random));
  q.normalize();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

void expect_same_motion(const Motion& a, const Motion& b) {
  ASSERT_EQ(a.skeleton.joint_count(), b.skeleton.joint_count());
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const Joint& x = a.skeleton.joints[j];
    const Joint& y = b.skeleton.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.offset, y.offset) << x.name;
    EXPECT_EQ(x.channels, y.channels) << x.name;
    EXPECT_EQ(x.first_channel, y.first_channel);
    ASSERT_EQ(x.end_site.has_value(), y.end_site.has_value()) << x.name;
    if (x.end_site) {
      EXPECT_EQ(*x.end_site, *y.end_site) << x.name;
    }
  }
  EXPECT_EQ(a.frame_time_s, b.frame_time_s);
  ASSERT_EQ(a.frames.rows(), b.frames.rows());
  ASSERT_EQ(a.frames.cols(), b.frames.cols());
  EXPECT_TRUE(a.frames == b.frames);
}

/// Largest difference of world joint positions, End Sites and rotations between two
/// motions of the same joints (matched by name, any order) over all frames.
struct PoseDifference {
  double position = 0.0;
  double rotation = 0.0;
};
PoseDifference pose_difference(const Motion& a, const Motion& b) {
  PoseDifference worst;
  Pose pa;
  Pose pb;
  std::vector<int> in_b;
  for (const Joint& joint : a.skeleton.joints) in_b.push_back(b.skeleton.find_joint(joint.name));
  for (int f = 0; f < a.frame_count(); ++f) {
    forward_kinematics(a.skeleton, std::span<const float>(a.frames.row(f).data(), a.frames.cols()), pa);
    forward_kinematics(b.skeleton, std::span<const float>(b.frames.row(f).data(), b.frames.cols()), pb);
    for (int j = 0; j < a.skeleton.joint_count(); ++j) {
      const int k = in_b[j];
      if (k < 0) {
        ADD_FAILURE() << "joint " << a.skeleton.joints[j].name << " missing";
        return worst;
      }
      worst.position = std::max(worst.position, (pa.position[j] - pb.position[k]).cwiseAbs().maxCoeff());
      worst.position = std::max(worst.position, (pa.end_site[j] - pb.end_site[k]).cwiseAbs().maxCoeff());
      worst.rotation = std::max(worst.rotation, (pa.rotation[j] - pb.rotation[k]).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

// ---------------------------------------------------------------- matrix -> Euler

TEST(EulerAngles, RecoverTheAnglesOfEveryOrder) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> outer(-179.0f, 179.0f);
  std::uniform_real_distribution<float> middle(-89.0f, 89.0f);
  for (const RotationOrder& order : kAllOrders) {
    for (int trial = 0; trial < 500; ++trial) {
      const std::array<float, 3> angles = {outer(random), middle(random), outer(random)};
      const Eigen::Vector3d recovered = euler_angles_from_matrix(compose(order, angles), order);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(recovered[a], angles[a], 1e-8) << "order " << order[0] << order[1] << order[2];
      }
    }
  }
}

TEST(EulerAngles, HandComputedRotations) {
  // Rz(90) in ZXY is (90, 0, 0); in XYZ it is (0, 0, 90); Rx(90) * Ry(90) in XYZ is (90, 90, 0)
  // at gimbal lock, where the last angle is set to 0.
  const Eigen::Matrix3d rz = compose({2, 0, 1}, {90.0f, 0.0f, 0.0f});
  EXPECT_TRUE(euler_angles_from_matrix(rz, {2, 0, 1}).isApprox(Eigen::Vector3d(90, 0, 0), 1e-12));
  EXPECT_TRUE(euler_angles_from_matrix(rz, {0, 1, 2}).isApprox(Eigen::Vector3d(0, 0, 90), 1e-12));
  const Eigen::Matrix3d locked = compose({0, 1, 2}, {90.0f, 90.0f, 0.0f});
  const Eigen::Vector3d angles = euler_angles_from_matrix(locked, {0, 1, 2});
  EXPECT_NEAR(angles[0], 90.0, 1e-9);
  EXPECT_NEAR(angles[1], 90.0, 1e-9);
  EXPECT_EQ(angles[2], 0.0);
}

TEST(EulerAngles, GimbalLockStillReproducesTheRotation) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> outer(-179.0f, 179.0f);
  for (const RotationOrder& order : kAllOrders) {
    for (float middle : {90.0f, -90.0f}) {
      for (int trial = 0; trial < 50; ++trial) {
        const Eigen::Matrix3d r = compose(order, {outer(random), middle, outer(random)});
        const Eigen::Vector3d angles = euler_angles_from_matrix(r, order);
        EXPECT_NEAR(std::abs(angles[1]), 90.0, 1e-6);
        const Eigen::Matrix3d back = compose(order, {float(angles[0]), float(angles[1]), float(angles[2])});
        EXPECT_LT((back - r).cwiseAbs().maxCoeff(), 1e-6);
      }
    }
  }
}

TEST(EulerAngles, AnyRotationInEveryOrder) {
  std::mt19937 random(3);
  for (const RotationOrder& order : kAllOrders) {
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::Matrix3d r = random_rotation(random);
      const Eigen::Vector3d angles = euler_angles_from_matrix(r, order);
      EXPECT_LE(std::abs(angles[1]), 90.0);
      EXPECT_LE(std::abs(angles[0]), 180.0);
      EXPECT_LE(std::abs(angles[2]), 180.0);
      // Rebuilt in double (float angles would cost ~1e-7).
      Eigen::Matrix3d back = Eigen::Matrix3d::Identity();
      for (int a = 0; a < 3; ++a) {
        back =
            back *
            Eigen::AngleAxisd(angles[a] * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(order[a])).toRotationMatrix();
      }
      EXPECT_LT((back - r).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(EulerAngles, NearestSolutionStaysContinuous) {
  const RotationOrder zxy = {2, 0, 1};
  // Past +180: the principal angles jump to -170, the nearest ones continue to 190.
  const Eigen::Matrix3d r = compose(zxy, {190.0f, 20.0f, -190.0f});
  EXPECT_TRUE(euler_angles_from_matrix(r, zxy).isApprox(Eigen::Vector3d(-170, 20, 170), 1e-6));
  EXPECT_TRUE(euler_angles_near(r, zxy, Eigen::Vector3d(185, 19, -185)).isApprox(Eigen::Vector3d(190, 20, -190), 1e-6));
  // A middle angle beyond 90 is the second solution (a0 + 180, 180 - a1, a2 + 180).
  const Eigen::Matrix3d bent = compose(zxy, {10.0f, 100.0f, 20.0f});
  EXPECT_TRUE(euler_angles_near(bent, zxy, Eigen::Vector3d(12, 98, 21)).isApprox(Eigen::Vector3d(10, 100, 20), 1e-6));
  EXPECT_TRUE(euler_angles_from_matrix(bent, zxy).isApprox(Eigen::Vector3d(-170, 80, -160), 1e-6));
}

TEST(EulerAngles, RejectsAnOrderThatIsNotAPermutation) {
  EXPECT_THROW(euler_angles_from_matrix(Eigen::Matrix3d::Identity(), {0, 0, 2}), std::invalid_argument);
  EXPECT_THROW(euler_angles_from_matrix(Eigen::Matrix3d::Identity(), {0, 1, 3}), std::invalid_argument);
}

// ---------------------------------------------------------------- the written text

Motion small_motion() {
  Motion motion;
  Joint hip;
  hip.name = "hip";
  hip.offset = Eigen::Vector3d(0, 0.5, 0);
  hip.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                  ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
  Joint knee;
  knee.name = "knee";
  knee.parent = 0;
  knee.offset = Eigen::Vector3d(0, -10.25, 1e-3);
  knee.channels = {ChannelType::Xrotation};
  knee.first_channel = 6;
  knee.end_site = Eigen::Vector3d(0, -5, 0);
  Joint arm;
  arm.name = "left arm";
  arm.parent = 0;
  arm.offset = Eigen::Vector3d(1, 2, 3);
  arm.first_channel = 7;
  motion.skeleton.joints = {hip, knee, arm};
  motion.frames.resize(2, 7);
  motion.frames << 1, 2, 3, 0.1f, -0.5f, 100, 1e-7f,  //
      -1, -2, -3, 1.0f / 3.0f, 0, -0.0f, 12345678;
  motion.frame_time_s = 1.0 / 120.0;
  return motion;
}

// Both options off: the skeleton's own channels and values, so a read gives them back.
BvhWriteOptions exact() {
  BvhWriteOptions options;
  options.three_rotation_channels = false;
  options.wrap_angles = false;
  return options;
}

TEST(BvhWriter, WritesTheStandardLayout) {
  // Tabs, End Site inside its joint, shortest float forms, a frame time that reads back
  // as the same double; the one-axis knee with all three rotation channels (Y and Z at 0).
  const std::string expected =
      "HIERARCHY\n"
      "ROOT hip\n"
      "{\n"
      "\tOFFSET 0 0.5 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT knee\n"
      "\t{\n"
      "\t\tOFFSET 0 -10.25 0.001\n"
      "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
      "\t\tEnd Site\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 -5 0\n"
      "\t\t}\n"
      "\t}\n"
      "\tJOINT left arm\n"
      "\t{\n"
      "\t\tOFFSET 1 2 3\n"
      "\t\tCHANNELS 0\n"
      "\t}\n"
      "}\n"
      "MOTION\n"
      "Frames: 2\n"
      "Frame Time: 0.008333333333333333\n"
      "1 2 3 0.1 -0.5 100 1e-07 0 0\n"
      "-1 -2 -3 0.33333334 0 -0 12345678 0 0\n";
  EXPECT_EQ(format_bvh(small_motion()), expected);
}

TEST(BvhWriter, WrapsAnglesOnlyWhenAsked) {
  Motion motion = small_motion();
  motion.frames(0, 3) = 540.0f;   // the same as 180
  motion.frames(1, 6) = -180.0f;  // the same as 180
  motion.frames(0, 0) = 1000.0f;  // a position: never wrapped
  BvhWriteOptions options = exact();
  options.wrap_angles = true;
  const Motion back = parse_bvh(format_bvh(motion, options), "wrapped.bvh");
  EXPECT_EQ(back.frames(0, 3), 180.0f);
  EXPECT_EQ(back.frames(1, 6), 180.0f);
  EXPECT_EQ(back.frames(0, 0), 1000.0f);
  EXPECT_EQ(back.frames(0, 6), 1e-7f);
  EXPECT_EQ(parse_bvh(format_bvh(motion, exact()), "as.bvh").frames(0, 3), 540.0f);
}

TEST(BvhWriter, RoundTripsTheDesignedMotionExactly) {
  const Motion motion = small_motion();
  expect_same_motion(parse_bvh(format_bvh(motion, exact()), "written.bvh"), motion);
}

TEST(BvhWriter, FixedPrecisionWritesThatManyDigits) {
  Motion motion = small_motion();
  BvhWriteOptions options = exact();
  options.precision = 3;
  const Motion lossy = parse_bvh(format_bvh(motion, options), "lossy.bvh");
  EXPECT_EQ(lossy.frames(1, 3), 0.333f);
  EXPECT_EQ(lossy.frames(1, 6), 1.23e7f);
  EXPECT_EQ(lossy.skeleton.joints[1].offset, motion.skeleton.joints[1].offset);  // offsets stay exact
  options.precision = 9;
  expect_same_motion(parse_bvh(format_bvh(motion, options), "nine.bvh"), motion);
}

TEST(BvhWriter, OptionsValidate) {
  EXPECT_EQ(BvhWriteOptions{}.Validate(), "");
  BvhWriteOptions options;
  options.precision = 18;
  EXPECT_EQ(options.Validate(), "precision = 18; violated: 0 <= precision <= 17");
  options.precision = -1;
  EXPECT_EQ(options.Validate(), "precision = -1; violated: 0 <= precision <= 17");
  EXPECT_THROW(format_bvh(small_motion(), options), std::invalid_argument);
}

TEST(BvhWriter, RejectsMotionsBvhCannotHold) {
  Motion wrong_width = small_motion();
  wrong_width.frames.conservativeResize(2, 6);
  EXPECT_THROW(format_bvh(wrong_width), std::invalid_argument);
  Motion no_frames = small_motion();
  no_frames.frames.resize(0, 7);
  EXPECT_THROW(format_bvh(no_frames), std::invalid_argument);
  Motion not_finite = small_motion();
  not_finite.frames(1, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(format_bvh(not_finite), std::invalid_argument);
  Motion no_time = small_motion();
  no_time.frame_time_s = 0.0;
  EXPECT_THROW(format_bvh(no_time), std::invalid_argument);
  for (const std::string name : {"", "two\nlines", " padded", "brace {"}) {
    Motion bad_name = small_motion();
    bad_name.skeleton.joints[1].name = name;
    EXPECT_THROW(format_bvh(bad_name), std::invalid_argument) << name;
  }
}

TEST(BvhWriter, WritesJointsDepthFirst) {
  // Built breadth-first: root, a, b, a's child. The file lists a's child under a, and the
  // columns move with it; poses are unchanged.
  Motion motion;
  for (int j = 0; j < 4; ++j) {
    Joint joint;
    joint.name = std::string(1, "rabc"[j]);
    joint.parent = j == 0 ? -1 : (j == 3 ? 1 : 0);
    joint.offset = Eigen::Vector3d(j, 1, 0);
    joint.channels = {ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
    joint.first_channel = 3 * j;
    motion.skeleton.joints.push_back(joint);
  }
  motion.frames.resize(3, 12);
  for (int i = 0; i < motion.frames.size(); ++i) motion.frames.data()[i] = static_cast<float>(i % 37) - 18.0f;
  const Motion back = parse_bvh(format_bvh(motion), "dfs.bvh");
  ASSERT_EQ(back.skeleton.joint_count(), 4);
  EXPECT_EQ(back.skeleton.joints[2].name, "c");
  EXPECT_EQ(back.skeleton.joints[2].parent, 1);
  EXPECT_EQ(back.skeleton.joints[3].name, "b");
  EXPECT_EQ(back.skeleton.joints[3].parent, 0);
  for (int f = 0; f < 3; ++f) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(back.frames(f, 6 + c), motion.frames(f, 9 + c));  // c's columns
      EXPECT_EQ(back.frames(f, 9 + c), motion.frames(f, 6 + c));  // b's columns
    }
  }
  const PoseDifference difference = pose_difference(motion, back);
  EXPECT_EQ(difference.position, 0.0);
  EXPECT_EQ(difference.rotation, 0.0);
}

// ---------------------------------------------------------------- non-identity axes

TEST(BvhWriter, ReexpressesRotationsAboutAnAxisInTheChannelOrder) {
  // ASF-style joints: local rotation C * R * C^T with random C, rotating about 3, 1 and 2
  // axes. The written file has identity axes and must give the same poses.
  std::mt19937 random(2024);
  Motion motion;
  const std::vector<std::vector<ChannelType>> layouts = {
      {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition, ChannelType::Xrotation,
       ChannelType::Yrotation, ChannelType::Zrotation},
      {ChannelType::Xrotation},
      {ChannelType::Zrotation, ChannelType::Xrotation},
      {ChannelType::Yrotation, ChannelType::Xrotation, ChannelType::Zrotation},
      {ChannelType::Zrotation, ChannelType::Yrotation, ChannelType::Xrotation}};
  int column = 0;
  for (std::size_t j = 0; j < layouts.size(); ++j) {
    Joint joint;
    joint.name = "bone" + std::to_string(j);
    joint.parent = static_cast<int>(j) - 1;
    joint.offset = Eigen::Vector3d(0.5 * j, 2.0, -1.0);
    joint.channels = layouts[j];
    joint.first_channel = column;
    joint.axis = random_rotation(random);
    column += static_cast<int>(layouts[j].size());
    motion.skeleton.joints.push_back(joint);
  }
  motion.skeleton.joints.back().end_site = Eigen::Vector3d(0, 3, 0);
  // A smooth take whose angles sweep well past ±180.
  const int n_frames = 400;
  motion.frames.resize(n_frames, column);
  std::uniform_real_distribution<float> rate(-3.0f, 3.0f);
  std::vector<float> rates(column);
  for (float& r : rates) r = rate(random);
  for (int f = 0; f < n_frames; ++f) {
    for (int c = 0; c < column; ++c) motion.frames(f, c) = rates[c] * f + 10.0f * std::sin(0.05f * f * (c + 1));
  }

  const Motion back = parse_bvh(format_bvh(motion), "axes.bvh");
  for (const Joint& joint : back.skeleton.joints) EXPECT_TRUE(joint.axis.isIdentity(0.0));
  // Joints rotating about fewer than three axes gain the missing ones after their own.
  EXPECT_EQ(back.skeleton.joints[1].channels,
            (std::vector<ChannelType>{ChannelType::Xrotation, ChannelType::Yrotation, ChannelType::Zrotation}));
  EXPECT_EQ(back.skeleton.joints[2].channels,
            (std::vector<ChannelType>{ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation}));
  EXPECT_EQ(back.skeleton.joints[3].channels, motion.skeleton.joints[3].channels);
  EXPECT_EQ(back.skeleton.joints[0].channels, motion.skeleton.joints[0].channels);
  // Positions pass through untouched.
  for (int f = 0; f < n_frames; ++f) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(back.frames(f, c), motion.frames(f, c));
  }
  const PoseDifference difference = pose_difference(motion, back);
  EXPECT_LT(difference.position, 1e-4);
  EXPECT_LT(difference.rotation, 1e-5);
  // Continuity: the written angles never jump by a turn between frames, while the
  // principal angles in (-180, 180] do (near gimbal lock a legitimate step can be large,
  // so the bound is half a turn).
  double largest_written_step = 0.0;
  for (int f = 1; f < n_frames; ++f) {
    for (int c = 3; c < back.frames.cols(); ++c) {
      largest_written_step =
          std::max(largest_written_step, double(std::abs(back.frames(f, c) - back.frames(f - 1, c))));
    }
  }
  EXPECT_LT(largest_written_step, 180.0);
  const Joint& last = motion.skeleton.joints.back();
  const RotationOrder order = {channel_axis(last.channels[0]), channel_axis(last.channels[1]),
                               channel_axis(last.channels[2])};
  double largest_principal_step = 0.0;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int f = 0; f < n_frames; ++f) {
    const std::span<const float> row(motion.frames.row(f).data(), motion.frames.cols());
    const Eigen::Vector3d angles = euler_angles_from_matrix(local_rotation(last, row), order);
    if (f > 0) largest_principal_step = std::max(largest_principal_step, (angles - previous).cwiseAbs().maxCoeff());
    previous = angles;
  }
  EXPECT_GT(largest_principal_step, 300.0);
}

TEST(BvhWriter, AsfTakeWrittenAsBvhKeepsItsPoses) {
  // The CMU ASF/AMC take: every bone has an axis; the BVH gives the same world poses.
  const Skeleton skeleton = read_asf(std::string(MV_SAMPLE_DATA_DIR) + "/86.asf");
  Motion motion = read_amc(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc", skeleton);
  int with_axis = 0;
  for (const Joint& joint : motion.skeleton.joints) with_axis += joint.axis.isIdentity(1e-12) ? 0 : 1;
  ASSERT_GT(with_axis, 10);
  const Motion back = parse_bvh(format_bvh(motion), "86_01.bvh");
  EXPECT_EQ(back.frame_count(), motion.frame_count());
  const PoseDifference difference = pose_difference(motion, back);
  EXPECT_LT(difference.position, 1e-4);  // ASF units (figure ~40 tall); measured 1.3e-6
  EXPECT_LT(difference.rotation, 1e-5);
}

// ---------------------------------------------------------------- the real BVH files

class BvhRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(BvhRoundTrip, ReadWriteReadIsIdentical) {
  const Motion original = read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/" + GetParam());
  const std::string written = format_bvh(original);
  const Motion back = parse_bvh(written, "written.bvh");
  expect_same_motion(back, original);
  EXPECT_EQ(format_bvh(back), written);  // writing is a fixed point
}

INSTANTIATE_TEST_SUITE_P(Cmu, BvhRoundTrip, ::testing::Values("14_07.bvh", "05_01.bvh", "cmu-13_26.bvh"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

// ---------------------------------------------------------------- write_bvh

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::path(MV_TEST_TMP_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(BvhWriter, WriteBvhReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = fresh_directory("bvh_writer_replace");
  const std::string path = (dir / "take.bvh").string();
  Motion motion = small_motion();
  write_bvh(motion, path, exact());
  expect_same_motion(read_bvh(path), motion);
  motion.frames(0, 0) = 42.0f;
  write_bvh(motion, path, exact());  // over an existing file
  EXPECT_EQ(read_bvh(path).frames(0, 0), 42.0f);
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"take.bvh"});
}

TEST(BvhWriter, WriteBvhFailsCleanly) {
  const fs::path dir = fresh_directory("bvh_writer_fail");
  EXPECT_THROW(write_bvh(small_motion(), (dir / "missing" / "take.bvh").string()), std::runtime_error);
  Motion bad = small_motion();
  bad.frame_time_s = -1.0;
  EXPECT_THROW(write_bvh(bad, (dir / "take.bvh").string()), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace mv::io
