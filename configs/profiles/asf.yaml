# ASF/AMC (the CMU database's native skeleton): bones named lhumerus, lradius, ...; root `root`.
name: asf
root: root
# ASF joints sit at the start of their bone; method-notes averages bone end points.
centroid_point: bone_end
substructures:
  - name: left_arm
    joints: [lclavicle, lhumerus, lradius, lwrist, lhand, lfingers, lthumb]
  - name: right_arm
    joints: [rclavicle, rhumerus, rradius, rwrist, rhand, rfingers, rthumb]
  - name: torso
    joints: [lowerback, upperback, thorax, lowerneck, upperneck, head]
# method-notes' 36 upper-body DOFs: spine and head 3 each; per arm clavicle 2, humerus 3,
# radius 1, wrist 1, hand 2 (fingers and thumbs left out).
dof_joints: [lowerback, upperback, thorax, lowerneck, upperneck, head,
             lclavicle, lhumerus, lradius, lwrist, lhand, rclavicle, rhumerus, rradius, rwrist, rhand]
