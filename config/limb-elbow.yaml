# The elbow of a real arm (docs/limb.md, "The real elbow"): the left biceps and triceps brachii of
# the Visible Human Male in their one frame (data/muscles/arm/, MIT; repaired by CGAL's alpha
# wrapping and meshed by gmsh: scripts/mesh-arm), the biceps a flexor on channel emg1, the
# triceps an extensor on emg2, both inserting on the forearm and arising from the upper arm.
#
# The flexion axis, estimated from the two muscles (the data has no bones), in the meshes' frame
# (m): the arm's long axis L is the mean of the muscles' directions from their proximal to their
# distal ends (the centroids of each end's last 10 mm): (-0.276, -0.142, -0.950); the
# anterior-posterior direction n is the triceps' distal end to the biceps' with its L part taken
# away: (0.413, 0.876, -0.251); the axis is L x n, so a positive angle turns the forearm
# anteriorly (flexion) and the biceps' torque is positive. Its centre: level with the triceps'
# distal end (the olecranon's tip lies on the epicondyles' line in extension, Hueter's line,
# and the flexion axis runs close below it through the trochlea and capitulum: London 1981) and
# 20 mm anterior of it (the triceps tendon's moment arm at extension: 2.4 cm at 30 deg in
# Sugisaki et al. 2010's MRI of 18 subjects).
#
# The biceps' distal tendon, which the data lacks, runs free from the belly's end to the radial
# tuberosity on the forearm (config/arm-biceps.yaml); the triceps inserts where its mesh ends, on
# the olecranon.
#
# Measured (myofemd simulate, driven from the meshes' pose to 50 deg over 0.6 s, both muscles at
# MVC, 5 ms steps; MyofemdCli.TheRealElbowFlexesTo50DegreesWithItsMomentArmsOnThePublishedTrend):
# the moment arms from the 3D loads at 0, 23 and 50 deg, the biceps' 1.37, 2.66 and 3.74 cm, the
# triceps' 1.90, 2.01 and 1.61 cm, against a polynomial fit of measured elbow moment arms
# (biomed.bas.bg MuscleArms: 1.96, 1.90, 2.93 and 2.37, 2.52, 2.34 cm): the published trend (the
# biceps' arm grows with flexion, the triceps' shrinks), not its sizes (docs/limb.md). Past about
# 52 deg the forearm turns the tuberosity toward the belly's end faster than the belly can
# shorten: the tendon goes slack and the free-ended belly's steps fail, so the range ends at 50
# deg until the humerus, brachialis and forearm (contact, tendon wrapping) are modelled.

limb:
  name: elbow
  bodies: [upper_arm, forearm]
  hinge:
    name: elbow_flexion
    parent: upper_arm
    child: forearm
    axis: [0.8681, -0.4616, -0.1834]
    centre: [0.03125, 0.10542, -0.59632]   # m
    range_deg: [-5, 50]       # from the meshes' pose, nearly full extension: see above
  mode: isometric

muscles:
  - name: biceps
    simulation: arm-biceps.yaml
    channel: emg1
    attachments: {origin: upper_arm, insertion: forearm}
  - name: triceps
    simulation: arm-triceps.yaml
    channel: emg2
    attachments: {origin: upper_arm, insertion: forearm}
