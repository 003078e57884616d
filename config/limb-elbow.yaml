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
# Measured (myofemd simulate, isometric at the meshes' pose, 5 ms steps): the triceps' moment
# arm from its 3D load 1.9 cm (Sugisaki 2010: 2.4 +- 0.1 cm at 30 deg, 1.7 at 110 deg), the
# biceps' 4.8 cm, twice the published 2 cm at extension (a polynomial fit of measured elbow
# moment arms: dBIC = 1.96 cm at 0 rad, 4.7 cm at pi/2; biomed.bas.bg MuscleArms): the segmented
# biceps ends at its musculotendinous junction, anterior of the axis, and its distal tendon to
# the radial tuberosity, which would bring the line of action in, is not in the data. Driven
# into flexion, the biceps, which shortens by its moment arm times the angle with no tendon to
# go slack, buckles past about 20 deg (failed steps): this elbow holds at its rest pose only,
# until a rest pose other than the meshes' (and the distal tendons) come.

limb:
  name: elbow
  bodies: [upper_arm, forearm]
  hinge:
    name: elbow_flexion
    parent: upper_arm
    child: forearm
    axis: [0.8681, -0.4616, -0.1834]
    centre: [0.03125, 0.10542, -0.59632]   # m
    range_deg: [-5, 20]       # from the meshes' pose, nearly full extension: see above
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
