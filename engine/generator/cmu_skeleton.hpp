#pragma once
// A CMU subject on the MotionBuilder-style 31-joint hierarchy (root `Hips`), built in code
// so that the generator needs no file. The built-in `motionbuilder` skeleton profile
// recognises it (same joint names, same channel layout as the CMU BVH conversions).

#include <array>
#include <string_view>

#include "engine/skeleton/skeleton.hpp"

namespace mv {

/// Joint indices of cmu_skeleton(), in depth-first (file) order.
// clang-format off
enum CmuJoint : int {
  kHips, kLHipJoint, kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase, kRHipJoint, kRightUpLeg, kRightLeg,
  kRightFoot, kRightToeBase, kLowerBack, kSpine, kSpine1, kNeck, kNeck1, kHead, kLeftShoulder, kLeftArm,
  kLeftForeArm, kLeftHand, kLeftFingerBase, kLeftHandIndex1, kLThumb, kRightShoulder, kRightArm,
  kRightForeArm, kRightHand, kRightFingerBase, kRightHandIndex1, kRThumb, kCmuJointCount
};
// clang-format on

/// Channels of cmu_skeleton(): 6 for the root, 3 for each of the other 30 joints.
inline constexpr int kCmuChannelCount = 96;

/// Column of a joint's first rotation channel (its Zrotation; Yrotation and Xrotation follow).
constexpr int cmu_rotation_column(int joint) { return joint == kHips ? 3 : 6 + 3 * (joint - 1); }

/// Joint names in depth-first (file) order; index = joint index in cmu_skeleton().
inline constexpr std::array<std::string_view, 31> kCmuJointNames = {
    "Hips",         "LHipJoint",      "LeftUpLeg",      "LeftLeg",         "LeftFoot",
    "LeftToeBase",  "RHipJoint",      "RightUpLeg",     "RightLeg",        "RightFoot",
    "RightToeBase", "LowerBack",      "Spine",          "Spine1",          "Neck",
    "Neck1",        "Head",           "LeftShoulder",   "LeftArm",         "LeftForeArm",
    "LeftHand",     "LeftFingerBase", "LeftHandIndex1", "LThumb",          "RightShoulder",
    "RightArm",     "RightForeArm",   "RightHand",      "RightFingerBase", "RightHandIndex1",
    "RThumb"};

/// The skeleton: root channels Xposition Yposition Zposition Zrotation Yrotation Xrotation,
/// every other joint Zrotation Yrotation Xrotation (96 channels); identity axes; offsets in
/// CMU length units (1/0.45 inch; about 26.6 units tall). Y is up, the figure faces +Z and
/// its left is +X; in the rest pose (all channels 0) the arms point sideways (T-pose).
/// metres_per_unit is left unset, as for any BVH file (a BVH carries no unit), so the
/// skeleton read back from a written file equals this one.
Skeleton cmu_skeleton();

}  // namespace mv
