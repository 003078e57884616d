# The paper's muscle with tissue that keeps its volume: config/paper.yaml with the belly's
# material nearly incompressible (docs/physics.md, "Nearly incompressible tissue"). Its
# deviatoric part is the paper's corotational law per tet; its volume is kept per node (average
# nodal pressure), which linear tets can do without locking. nu = 0.4995: bulk modulus
# kappa = E / (3 (1 - 2 nu)) = 333 MPa, a thousand times the shear modulus, close to the
# tendon's E, so the system's stiffness contrast stays where the paper's is.

mesh:
  generate: fusiform        # the paper's spindle (or file: your.msh, with scale)
  refine: 1                 # 1: the paper's 7128 tets; 2 and 4: about 8x and 64x

# Attachments by name, here the generator's surface groups (its end sections); a mesh file's
# physical surface groups, or a plane / box / sphere, name them the same way. Both fixed.
attachments:
  origin: {surface: origin}
  insertion: {surface: insertion}   # the tendon force is its reaction along the line of action

materials:                  # by volume group (region) name
  muscle:
    youngs_modulus: 1.0e6   # Pa; passive muscle, within the 0.1-1 MPa of in-vivo elastography
    poisson_ratio: 0.4995   # kappa = 1000 mu: V/V0 within 0.1 % under the fibers' full pull
    density: 1060           # kg/m^3, skeletal muscle (Mendez & Keys 1960)
    model: nearly_incompressible
  tendon:
    youngs_modulus: 400.0e6 # Pa; below the ~1.2 GPa of human tendon (Maganaris & Paul 1999)
    poisson_ratio: 0.45
    density: 1060

fem:
  step_s: 0.001             # s
  rotation: qr              # qr (SOFA's "large") | polar | none
  mass: lumped              # lumped | consistent
  rayleigh_mass: 0.1        # alpha, 1/s
  rayleigh_stiffness: 0.1   # beta, s
  gravity: [0, -9.81, 0]    # m/s^2, across the muscle's axis (+z)
  solver: pcg-factor        # pcg-factor | cholmod | pcg-jacobi | pcg-two-level
  newton_iterations: 0
  refresh_iterations: 3     # refactor the CG preconditioner when a solve needs more
  refresh_lag_s: 0.15       # ... and swap the new factor in this much later (the daemon
                            # factorises it on another core meanwhile; 0: at the next step).
                            # The paper's 0.06 s is too short here: the nodal volume term's
                            # patch-wide couplings double the factor, and live at 5 ms steps
                            # the refresh thread came late for 8 of 9 swaps
  cg_tolerance: 1.0e-4      # relative residual of each step's solve: on the bundled recording
                            # 1.6 CG iterations per step against 2.5 at 1e-6, the tendon force
                            # within 0.15 mN (2e-7 of its 861 N peak) of 1e-6's

fiber:
  source: generator         # the paper's 61 fibers through the section points (or laplace,
                            # file, constant: computed or read on any mesh)
  max_isometric_force: 1000 # N, F0 (the paper)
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
