#pragma once
// The force-velocity experiment (the paper's Fig. 7 in myofemd's numbering): a muscle-tendon
// unit at full activation, held at a length, then moved at a constant speed; its steady force
// over the isometric force at the ramp's end length, against the Hill force-velocity curve at
// the fibers' measured rate. Through the 3D muscle with a driven insertion, and through the 1D
// Hill unit moved the same way.
//
// The ramp lasts kRampTime, four of the force's time constants (about 25 ms). A shortening
// ramp runs from +|v| T / 2 to -|v| T / 2 about the rest length, a lengthening one from -v T
// up to the rest length: the ends stay off the descending limb of force-length, where an
// isometric muscle at full activation does not settle (its uniform state is unstable).

#include "fiber/hill_muscle_tendon.hpp"
#include "sim/muscle_definition.hpp"
#include "sim/muscle_simulator.hpp"

namespace myofem {

struct ForceVelocityPoint {
  double speed = 0;       ///< the unit's speed asked for, optimal lengths per second
  double mtu_speed = 0;   ///< m/s: the unit's measured rate at the ramp's end
  double fiber_rate = 0;  ///< the fibers' mean rate there (optimal lengths per second)
  double force = 0;       ///< N: the tendon force at the ramp's end
  double iso_force = 0;   ///< N: the isometric force at the ramp's end length, settled
  /// The active part of the force over the isometric's: in 3D the passive solid's force at the
  /// same lengths and speed (a = 0) is taken out of both; the 1D unit has none.
  double force_ratio = 0;
  double curve = 0;  ///< fv(fiber_rate), the config's Hill curve
  bool ok = false;   ///< every step succeeded and the isometric force settled
};

/// One ramp of the 3D muscle at `speed` optimal lengths per second. `driven` has its insertion
/// driven along the line of action (AttachmentKind::kTranslation); `optimal_length` (m) turns
/// the speed into m/s.
ForceVelocityPoint force_velocity_ramp(const MuscleDefinition& driven, const SimulatorConfig& c,
                                       double speed, double optimal_length);

/// The same ramp of the 1D Hill unit (steps of `step_s`). Lengthening faster than the
/// eccentric plateau's rate has no steady state in 1D (the unit's inverse of fv stops there
/// and its tendon takes the rest).
ForceVelocityPoint force_velocity_ramp_1d(const HillMuscleTendonParams& p, double step_s,
                                          double speed);

}  // namespace myofem
