// The generator's figure against the real file its offsets came from, and against the
// skeleton profile that must recognise it.

#include "engine/generator/cmu_skeleton.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/segment/kcs.hpp"
#include "engine/segment/skeleton_profile.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/bvh.hpp"

namespace mv {
namespace {

TEST(CmuSkeleton, JointNamesAndChannelLayout) {
  const Skeleton s = cmu_skeleton();
  EXPECT_NO_THROW(s.validate());
  const std::vector<std::string> expected = {
      "Hips",         "LHipJoint",      "LeftUpLeg",      "LeftLeg",         "LeftFoot",
      "LeftToeBase",  "RHipJoint",      "RightUpLeg",     "RightLeg",        "RightFoot",
      "RightToeBase", "LowerBack",      "Spine",          "Spine1",          "Neck",
      "Neck1",        "Head",           "LeftShoulder",   "LeftArm",         "LeftForeArm",
      "LeftHand",     "LeftFingerBase", "LeftHandIndex1", "LThumb",          "RightShoulder",
      "RightArm",     "RightForeArm",   "RightHand",      "RightFingerBase", "RightHandIndex1",
      "RThumb"};
  ASSERT_EQ(s.joint_count(), 31);
  for (int j = 0; j < 31; ++j) EXPECT_EQ(s.joints[j].name, expected[j]);
  EXPECT_EQ(s.channel_count(), kCmuChannelCount);
  EXPECT_EQ(s.joints[0].channels,
            (std::vector<ChannelType>{ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                                      ChannelType::Zrotation, ChannelType::Yrotation, ChannelType::Xrotation}));
  for (int j = 1; j < 31; ++j) {
    EXPECT_EQ(s.joints[j].channels,
              (std::vector<ChannelType>{ChannelType::Zrotation, ChannelType::Yrotation, ChannelType::Xrotation}));
    EXPECT_EQ(cmu_rotation_column(j), s.joints[j].first_channel);
  }
  EXPECT_EQ(cmu_rotation_column(kHips), 3);
  EXPECT_EQ(s.find_joint("RThumb"), kRThumb);
  EXPECT_FALSE(s.metres_per_unit.has_value());
}

// Hierarchy, offsets and End Sites are those of the CMU subject in the sample file.
TEST(CmuSkeleton, MatchesTheSampleFileItCameFrom) {
  const Motion sample = io::read_bvh(std::string(MV_SAMPLE_DATA_DIR) + "/cmu-13_26.bvh");
  const Skeleton s = cmu_skeleton();
  ASSERT_EQ(sample.skeleton.joint_count(), s.joint_count());
  for (int j = 0; j < s.joint_count(); ++j) {
    const Joint& a = s.joints[j];
    const Joint& b = sample.skeleton.joints[j];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.parent, b.parent) << a.name;
    EXPECT_EQ(a.channels, b.channels) << a.name;
    EXPECT_EQ(a.first_channel, b.first_channel) << a.name;
    EXPECT_LT((a.offset - b.offset).norm(), 1e-9) << a.name;
    ASSERT_EQ(a.end_site.has_value(), b.end_site.has_value()) << a.name;
    if (a.end_site) {
      EXPECT_LT((*a.end_site - *b.end_site).norm(), 1e-9) << a.name;
    }
  }
}

TEST(CmuSkeleton, RecognisedByTheMotionBuilderProfile) {
  const ResolvedProfile profile = resolve_profile(cmu_skeleton(), io::builtin_profiles());
  EXPECT_EQ(profile.name, "motionbuilder");
  EXPECT_EQ(profile.substructures.size(), 3u);
  // 14 upper-body joints × 3 rotation channels.
  EXPECT_EQ(profile.dof_columns.size(), 42u);
}

TEST(CmuSkeleton, SubjectIsAboutOneAndAHalfMetresTall) {
  // CMU units are 1/0.45 inch: 1.5 m = 26.6 units.
  const double height_m = body_height(cmu_skeleton()) * 0.0254 / 0.45;
  std::printf("[ cmu skeleton ] rest-pose height %.3f m\n", height_m);
  EXPECT_GT(height_m, 1.4);
  EXPECT_LT(height_m, 1.7);
}

}  // namespace
}  // namespace mv
