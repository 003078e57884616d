#include "sim/force_velocity_ramps.hpp"

#include <algorithm>
#include <cmath>

#include "fiber/hill_curves.hpp"
#include "sim/paper_experiments.hpp"

namespace myofem {
namespace {

constexpr double kRampTime = 0.1;    // s: four of the force's time constants
constexpr double kMoveTime = 0.2;    // s: from rest to the ramp's start, before settling
constexpr double kSettleTime = 2.0;  // s of steps, at most, for the 1D unit to settle

// The ramp's start and end (m from the rest length) for a speed of `v` m/s.
struct Span {
  double start, end;
};
Span span_of(double v) {
  const double end = std::min(0.0, 0.5 * v * kRampTime);
  return {end - v * kRampTime, end};
}

// Moves the driven insertion from where it is to `change` (m) at a constant speed over `seconds`.
bool move_to(MuscleSimulator& sim, double change, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / sim.config().step));
  const double from = sim.motion();
  bool ok = true;
  for (int k = 1; k <= steps; ++k) {
    sim.set_motion(from + (change - from) * k / steps);
    ok &= sim.step(0.0).report.ok;
  }
  return ok;
}

// The 3D ramp at `activation`: the state at its end, and the settled isometric force at its end
// length.
ForceVelocityPoint ramp_at(const MuscleDefinition& d, const SimulatorConfig& c, double activation,
                           double v) {
  const Span s = span_of(v);
  ForceVelocityPoint r;
  r.ok = true;
  {
    MuscleSimulator sim(d, c);
    sim.set_activation_override(activation);
    r.ok &= move_to(sim, s.start, kMoveTime);
    settle(sim, activation);
    const int steps = static_cast<int>(std::lround(kRampTime / c.step));
    for (int k = 1; k <= steps; ++k) {
      sim.set_motion(s.start + v * k * c.step);
      r.ok &= sim.step(0.0).report.ok;
    }
    r.force = sim.outputs().force;
    r.fiber_rate = sim.outputs().fibers.strain_rate_mean;
    r.mtu_speed = sim.outputs().mtu_velocity;
  }
  MuscleSimulator sim(d, c);
  sim.set_activation_override(activation);
  r.ok &= move_to(sim, s.end, kMoveTime);
  const SettledPoint p = settle(sim, activation);
  r.ok &= p.settled;
  r.iso_force = p.tendon_force;
  return r;
}

}  // namespace

ForceVelocityPoint force_velocity_ramp(const MuscleDefinition& driven, const SimulatorConfig& c,
                                       double speed, double optimal_length) {
  const double v = speed * optimal_length;
  ForceVelocityPoint active = ramp_at(driven, c, 1.0, v);
  const ForceVelocityPoint passive = ramp_at(driven, c, 0.0, v);
  active.speed = speed;
  active.ok &= passive.ok;
  active.force_ratio = (active.force - passive.force) / (active.iso_force - passive.iso_force);
  active.curve = force_velocity(c.hill, active.fiber_rate);
  return active;
}

ForceVelocityPoint force_velocity_ramp_1d(const HillMuscleTendonParams& p, double h, double speed) {
  const double v = speed * p.optimal_length;
  const Span s = span_of(v);
  HillMuscleTendon ramped(p), held(p);
  const double rest = ramped.length();
  ramped.set_length(rest + s.start);
  held.set_length(rest + s.end);
  const int settle_steps = static_cast<int>(std::lround(kSettleTime / h));
  for (int k = 0; k < settle_steps; ++k) {
    ramped.step(1.0, h);
    held.step(1.0, h);
  }
  const int steps = static_cast<int>(std::lround(kRampTime / h));
  const double before = ramped.length();
  for (int k = 1; k <= steps; ++k) {
    ramped.set_length(rest + s.start + v * k * h);
    ramped.step(1.0, h);
  }
  ForceVelocityPoint r;
  r.speed = speed;
  r.mtu_speed = (ramped.length() - before) / (steps * h);
  r.fiber_rate = ramped.fiber_rate(1.0);
  r.force = ramped.force();
  r.iso_force = held.force();
  r.force_ratio = r.force / r.iso_force;
  r.curve = force_velocity(p.hill, r.fiber_rate);
  r.ok = std::isfinite(r.force_ratio);
  return r;
}

}  // namespace myofem
