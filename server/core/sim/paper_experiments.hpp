#pragma once
// The experiments behind the paper's figures (Berranen et al. Fig. 3-5), as data: isometric
// contractions of the fusiform muscle settled to equilibrium for a range of initial lengths
// (both fixed ends moved) or of the fibers' optimal length.

#include <span>
#include <vector>

#include "emg/emg_excitation.hpp"

#include "sim/muscle_simulator.hpp"

namespace myofem {

/// One settled isometric state.
struct SettledPoint {
  double parameter = 0;    ///< initial length / natural length, or optimal / rest length
  double activation = 0;   ///< unitless
  double strain_mean = 0;  ///< contractile strain eps_c (unitless)
  double strain_min = 0, strain_max = 0;
  double contractile_force = 0;  ///< N, the fibers' force
  double axial_fiber_force = 0;  ///< N, its component along the muscle axis
  double tendon_force = 0;       ///< N, axial reaction at the distal end (active + passive)
  double max_belly_radius = 0;   ///< m
  double volume_ratio = 1;       ///< V / V0
  bool settled = false;          ///< the force stopped changing (else: no equilibrium reached)
};

/// Largest distance (m) from the muscle's axis (z) of a node of its contractile tets (the
/// belly) in sim's current state.
double max_belly_radius(const MuscleSimulator& sim);

/// Settles `sim` at a constant activation: steps until the tendon force changes by less than
/// 1e-4 N per step for 20 steps, or `max_time` (s) has passed.
SettledPoint settle(MuscleSimulator& sim, double activation, double max_time = 3.0);

/// Moves both fixed ends so that the muscle's length is `stretch` times its natural length
/// (every node scaled along the axis about the middle), at rest.
void stretch_muscle(MuscleSimulator& sim, double stretch);

/// Fig. 3 and 5 by moving the ends: for each stretch, settled at `activation`.
std::vector<SettledPoint> sweep_initial_length(const MuscleDefinition& muscle,
                                               const SimulatorConfig& config,
                                               const std::vector<double>& stretches,
                                               double activation);

/// Fig. 3 by the fibers' optimal length (natural length, full activation).
std::vector<SettledPoint> sweep_optimal_length(const MuscleDefinition& muscle,
                                               const SimulatorConfig& config,
                                               const std::vector<double>& ratios);

/// Fig. 6: an EMG channel (sampled at fs, Hz) through the 3D model and through the 1D Hill
/// muscle-tendon unit driven by the same activation; forces normalised by their peaks.
struct HillComparison {
  std::vector<double> time, excitation, activation, force_3d, force_1d;  ///< s, -, -, N, N
  double correlation = 0;     ///< Pearson, of the normalised forces
  double rms_difference = 0;  ///< of the normalised forces (unitless)
};
/// @pre emg parameters valid for fs, mvc set.
HillComparison compare_with_hill_1d(const MuscleDefinition& muscle, const SimulatorConfig& config,
                                    const EmgFilterParams& emg, double fs,
                                    std::span<const double> samples);

}  // namespace myofem
