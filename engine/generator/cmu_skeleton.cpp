#include "engine/generator/cmu_skeleton.hpp"

#include <optional>

namespace mv {
namespace {

struct JointRow {
  int parent;
  double x, y, z;
  bool has_end_site;
  double ex, ey, ez;
};

// Offsets of the CMU subject in data/sample/cmu-13_26.bvh (CMU subject 13, trial 26, in
// the MotionBuilder-friendly conversion), copied once, in the same order as kCmuJointNames.
// The subject's small left/right asymmetries are kept: they are real.
constexpr JointRow kRows[31] = {
    {-1, 0, 0, 0, false, 0, 0, 0},                                       // Hips
    {0, 0, 0, 0, false, 0, 0, 0},                                        // LHipJoint
    {1, 1.57338, -1.94743, 0.52196, false, 0, 0, 0},                     // LeftUpLeg
    {2, 2.60333, -7.15259, 0, false, 0, 0, 0},                           // LeftLeg
    {3, 2.77855, -7.63400, 0, false, 0, 0, 0},                           // LeftFoot
    {4, 0.19847, -0.54529, 2.28466, true, 0, 0, 1.17993},                // LeftToeBase
    {0, 0, 0, 0, false, 0, 0, 0},                                        // RHipJoint
    {6, -1.61527, -1.94743, 0.52196, false, 0, 0, 0},                    // RightUpLeg
    {7, -2.53829, -6.97390, 0, false, 0, 0, 0},                          // RightLeg
    {8, -2.80762, -7.71387, 0, false, 0, 0, 0},                          // RightFoot
    {9, -0.30536, -0.83898, 2.28801, true, 0, 0, 1.21323},               // RightToeBase
    {0, 0, 0, 0, false, 0, 0, 0},                                        // LowerBack
    {11, -0.04381, 1.99497, -0.19778, false, 0, 0, 0},                   // Spine
    {12, -0.01959, 2.01295, -0.04372, false, 0, 0, 0},                   // Spine1
    {13, 0, 0, 0, false, 0, 0, 0},                                       // Neck
    {14, -0.05459, 1.76913, 0.09708, false, 0, 0, 0},                    // Neck1
    {15, 0.09461, 1.77368, -0.11172, true, 0.03812, 1.78157, -0.04834},  // Head
    {13, 0, 0, 0, false, 0, 0, 0},                                       // LeftShoulder
    {17, 3.50922, 1.24034, -0.28866, false, 0, 0, 0},                    // LeftArm
    {18, 5.40188, 0, 0, false, 0, 0, 0},                                 // LeftForeArm
    {19, 3.68559, 0, 0, false, 0, 0, 0},                                 // LeftHand
    {20, 0, 0, 0, false, 0, 0, 0},                                       // LeftFingerBase
    {21, 0.61753, 0, 0, true, 0.49787, 0, 0},                            // LeftHandIndex1
    {20, 0, 0, 0, true, 0.50547, 0, 0.50547},                            // LThumb
    {13, 0, 0, 0, false, 0, 0, 0},                                       // RightShoulder
    {24, -2.95373, 1.39649, -0.27346, false, 0, 0, 0},                   // RightArm
    {25, -6.10670, 0, 0, false, 0, 0, 0},                                // RightForeArm
    {26, -3.63052, 0, 0, false, 0, 0, 0},                                // RightHand
    {27, 0, 0, 0, false, 0, 0, 0},                                       // RightFingerBase
    {28, -0.58385, 0, 0, true, -0.47071, 0, 0},                          // RightHandIndex1
    {27, 0, 0, 0, true, -0.47790, 0, 0.47790},                           // RThumb
};

}  // namespace

Skeleton cmu_skeleton() {
  Skeleton skeleton;
  int column = 0;
  for (std::size_t j = 0; j < kCmuJointNames.size(); ++j) {
    const JointRow& row = kRows[j];
    Joint joint;
    joint.name = std::string(kCmuJointNames[j]);
    joint.parent = row.parent;
    joint.offset = Eigen::Vector3d(row.x, row.y, row.z);
    if (j == 0) {
      joint.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                        ChannelType::Zrotation, ChannelType::Yrotation, ChannelType::Xrotation};
    } else {
      joint.channels = {ChannelType::Zrotation, ChannelType::Yrotation, ChannelType::Xrotation};
    }
    joint.first_channel = column;
    column += static_cast<int>(joint.channels.size());
    if (row.has_end_site) joint.end_site = Eigen::Vector3d(row.ex, row.ey, row.ez);
    skeleton.joints.push_back(std::move(joint));
  }
  return skeleton;
}

}  // namespace mv
