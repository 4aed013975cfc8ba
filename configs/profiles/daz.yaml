# DAZ-style BVH (Bruce Hahne's "DAZ-friendly" CMU conversion): 43 joints, root `hip`.
name: daz
root: hip
# Joint positions (BVH joints sit where they rotate).
centroid_point: joint
substructures:
  - name: left_arm
    joints: [lCollar, lShldr, lForeArm, lHand]
  - name: right_arm
    joints: [rCollar, rShldr, rForeArm, rHand]
  - name: torso
    joints: [abdomen, chest, neck, head]
# Upper body without fingers; collars are constant in these files and drop out as unmoving.
dof_joints: [abdomen, chest, neck, head, lCollar, lShldr, lForeArm, lHand, rCollar, rShldr, rForeArm, rHand]
