# MotionBuilder-style BVH (Hahne's "MotionBuilder-friendly" CMU conversion): 31 joints, root `Hips`.
name: motionbuilder
root: Hips
centroid_point: joint
substructures:
  - name: left_arm
    joints: [LeftShoulder, LeftArm, LeftForeArm, LeftHand, LeftFingerBase, LeftHandIndex1, LThumb]
  - name: right_arm
    joints: [RightShoulder, RightArm, RightForeArm, RightHand, RightFingerBase, RightHandIndex1, RThumb]
  - name: torso
    joints: [LowerBack, Spine, Spine1, Neck, Neck1, Head]
dof_joints: [LowerBack, Spine, Spine1, Neck, Neck1, Head, LeftShoulder, LeftArm, LeftForeArm, LeftHand,
             RightShoulder, RightArm, RightForeArm, RightHand]
