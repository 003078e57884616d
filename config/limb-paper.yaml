# Two of the paper's muscles on one hinge (docs/limb.md): a flexor and, 60 mm beside it, an
# extensor, the hinge between them 20 mm short of their insertions, so each pulls 30 mm from
# the axis and they oppose. A limb of known geometry, to check a joint against: the bundled
# elbow of a real arm is the next one. Each muscle is config/paper.yaml, on its EMG channel.

limb:
  name: paper_pair
  bodies: [upper, lower]
  hinge:
    name: hinge
    parent: upper
    child: lower              # the insertions' body: it turns with the joint angle
    axis: [1, 0, 0]           # the flexor's positive torque turns it this way (right hand)
    centre: [0, 0.03, 0.20]   # m, in the meshes' frame (the muscles run along +z, 0 to 0.22)
    range_deg: [-30, 60]      # from the rest pose the meshes were built in
  mode: isometric             # isometric | driven (simulate --motion ANGLE) | free
  # free:                     # mode free: the child's mass properties and gravity
  #   mass_kg: 15
  #   centre_of_mass: [0, 0.03, 0.50]
  #   inertia_kg_m2: 1.36     # about the hinge axis
  #   gravity: [0, 0, 9.81]   # m/s^2: here hanging along the arm
  #   external_torque_n_m: 0

muscles:
  - name: flexor
    simulation: paper.yaml
    channel: emg1             # the EMG recording's channel label (myofem-synth --channels 2: emg1, emg2)
    attachments: {origin: upper, insertion: lower}
  - name: extensor
    simulation: paper.yaml
    channel: emg2
    offset: [0, 0.06, 0]      # m: this copy 60 mm along +y
    attachments: {origin: upper, insertion: lower}
