# The left biceps brachii of the Visible Human Male, from the real arm's surfaces (data/muscles/arm/,
# MIT): repaired by CGAL's alpha wrapping and meshed by Debian's gmsh (scripts/mesh-arm: 4 946
# tets at an 8 mm target edge), in the arm's own frame (mm, z up the arm), beside its triceps
# (config/arm-triceps.yaml). Its origin and insertion are named by boxes across its ends; fibers
# traced through the Laplace flux field. The rest as config/biceps.yaml's. A muscle of the elbow
# of config/limb-elbow.yaml.

mesh:
  file: ../data/muscles/arm/biceps.msh
  scale: 0.001              # the mesh is in mm

# Boxes in the mesh's mm over its thin ends. Insertion: the distal 10 mm (the mesh ends at
# z = -625, at the musculotendinous junction), tied by a free tendon (docs/muscles.md, "A free
# tendon") to the radial tuberosity, which the data (muscles, no bones) lacks: 40 mm distal of
# the elbow's flexion axis (config/limb-elbow.yaml) along the arm's long axis, about where
# OpenSim's upper-extremity models put it (MoBL-ARMS, after Holzbaur et al. 2005: 37.5 mm down
# the radius from its frame's origin at the elbow),
# and 10 mm anterior, where it faces in a supinated forearm; 2.5 mm along the axis, level with
# the belly's end. Its stiffness: E A / L, the paper's 400 MPa tendon, 6 mm across, 53 mm from
# the belly's end. Origin: the proximal 44 mm, the two heads above where they part (the mesh's
# top is z = -294; with the top 20 mm alone, a fiber traced up one head left the mesh 25 mm
# short of it).
attachments:
  origin: {box: {min: [-1000, -1000, -335], max: [1000, 1000, 0]}}
  insertion:
    box: {min: [-1000, -1000, -1000], max: [1000, 1000, -615]}
    tendon: {to: [26.5, 107.3, -637.3], stiffness_n_per_m: 2.1e5}

materials:                  # the mesh's one group is muscle ("default": tets in no group) ...
  muscle:
    youngs_modulus: 1.0e6   # Pa, as the paper muscle's
    poisson_ratio: 0.45
    density: 1060           # kg/m^3
  aponeurosis:              # ... but for its distal 10 mm, where the fibres end on the tendon:
    box: {min: [-1000, -1000, -1000], max: [1000, 1000, -615]}   # mm, tets by centroid
    tissue: muscle          # stiff, fibres traced through it as before (their
                            # last 10 mm barely change length)
    youngs_modulus: 5.0e7   # Pa: 50x the belly's (10 MPa let a tet at its tip invert under a full
                            # contraction; the paper's tendon's 400 MPa about 1.7x the CG iterations)
    poisson_ratio: 0.45
    density: 1100           # kg/m^3

fem:
  step_s: 0.001             # s
  rotation: qr              # qr (SOFA's "large") | polar | none
  mass: lumped              # lumped | consistent
  rayleigh_mass: 0.1        # alpha, 1/s
  rayleigh_stiffness: 0.1   # beta, s
  gravity: [0, 0, 0]        # m/s^2: off (the arm's posture is not modelled)
  solver: pcg-factor        # pcg-factor | cholmod | pcg-jacobi | pcg-two-level
  newton_iterations: 0
  refresh_iterations: 3     # refactor the CG preconditioner when a solve needs more
  refresh_lag_s: 0.05       # ... and swap the new factor in this much later (the daemon
                            # factorises it on its refresh thread meanwhile; 0: at the next
                            # step). The driven elbow offline (1.6 s, 0-50 deg at MVC, 5 ms steps)
                            # ran at 0.28x real time with 0.05 s, 0.21x with 0.15, 0.24x with 0:
                            # the biceps' free end takes up to 200 CG iterations a step on a
                            # stale factor while its activation rises. Live on two cores a
                            # refresh may then come late (ServerStatus_.late_refreshes), which
                            # the deterministic mode waits for
  cg_tolerance: 1.0e-4      # relative residual of each step's solve (config/biceps.yaml's)

fiber:
  source: laplace           # traced origin to insertion through the flux field
  count: 100                # fibers, seeded over the mid cross-section, F0 split by area
  elements: 10              # Hill elements per fiber
  max_isometric_force: 1060 # N: OpenSim's arm26 BIClong 624 + BICshort 436 (Holzbaur 2005)
  fl_width: 0.67            # b: sqrt(0.45), Thelen 2003's force-length width
  shortening_shape: 0.25    # Vsh: Hill 1938's a/F0
  max_velocity: 10          # optimal lengths per second (Zajac 1989)
  eccentric_plateau: 1.4    # fv when lengthening (Thelen 2003, Millard et al. 2013)
  optimal_length_ratio: 1.0 # optimal length / rest length of the contractile elements
  jacobian: true            # fibers' Jacobian in the implicit step

emg:
  highpass_order: 4         # Butterworth; CEINMS (Pizzolato et al. 2015)
  highpass_hz: 30
  notch_hz: 50              # powerline: 0 (off), 50 or 60
  lowpass_order: 2          # envelope
  lowpass_hz: 6
  mvc: calibrate            # or a number: the envelope at MVC, in the recording's units
  # mvc_window_s: [start, end] (s): calibrate over part of the recording; left out, over
  # the whole of it (a recording whose largest burst comes late is calibrated by that burst)

activation:
  model: first_order        # first_order (Thelen 2003) | neural (Lloyd & Besier 2003)
  tau_activation_ms: 15     # Thelen 2003 (Millard 2013: 10)
  tau_deactivation_ms: 50   # Thelen 2003 (Millard 2013: 40)
  gamma1: -0.5              # neural model: recursive filter at reference_rate_hz
  gamma2: -0.5
  reference_rate_hz: 1000
  delay_ms: 10              # electromechanical delay (Lloyd & Besier 2003: 10-100 ms fits)
  shape: -1.0               # A in (-3, 0]

output:
  surface_rate_hz: 30       # .vtu frames per simulated second
