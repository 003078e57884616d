#include "sim/paper_experiments.hpp"

#include "fiber/hill_muscle_tendon.hpp"
#include "sim/muscle_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace myofem {

double max_belly_radius(const MuscleSimulator& sim) {
  const TetMesh& mesh = sim.muscle().mesh;
  double r = 0;
  for (int e = 0; e < mesh.tet_count(); ++e) {
    if (mesh.region[e] != Region::kMuscle) continue;
    for (int n : mesh.tets[e]) r = std::max(r, sim.state().x.col(n).head<2>().norm());
  }
  return r;
}

SettledPoint settle(MuscleSimulator& sim, double activation, double max_time) {
  sim.set_activation_override(activation);
  SettledPoint p;
  p.activation = activation;
  double last = std::numeric_limits<double>::quiet_NaN();
  int quiet = 0;
  const int max_steps = static_cast<int>(max_time / sim.config().step);
  for (int k = 0; k < max_steps; ++k) {
    const MuscleOutputs& out = sim.step(0.0);
    if (!out.report.ok) break;
    quiet = std::abs(out.force - last) < 1e-4 ? quiet + 1 : 0;
    last = out.force;
    if (quiet >= 20) {
      p.settled = true;
      break;
    }
  }
  const MuscleOutputs& out = sim.outputs();
  p.strain_mean = out.fibers.strain_mean;
  p.strain_min = out.fibers.strain_min;
  p.strain_max = out.fibers.strain_max;
  p.contractile_force = out.contractile_force;
  p.axial_fiber_force = out.axial_fiber_force;
  p.tendon_force = out.force;
  p.volume_ratio = out.volume_ratio;
  p.max_belly_radius = max_belly_radius(sim);
  return p;
}

void stretch_muscle(MuscleSimulator& sim, double stretch) {
  const Eigen::Matrix3Xd& rest = sim.model().mesh().rest;
  const double z_mid = 0.5 * (rest.row(2).minCoeff() + rest.row(2).maxCoeff());
  FemState& s = sim.mutable_state();
  s.x = rest;
  s.x.row(2) = (rest.row(2).array() - z_mid) * stretch + z_mid;
  s.v.setZero();
}

std::vector<SettledPoint> sweep_initial_length(const MuscleDefinition& muscle,
                                               const SimulatorConfig& config,
                                               const std::vector<double>& stretches,
                                               double activation) {
  std::vector<SettledPoint> points;
  for (double lambda : stretches) {
    MuscleSimulator sim(muscle, config);
    stretch_muscle(sim, lambda);
    SettledPoint p = settle(sim, activation);
    p.parameter = lambda;
    points.push_back(p);
  }
  return points;
}

std::vector<SettledPoint> sweep_optimal_length(const MuscleDefinition& muscle,
                                               const SimulatorConfig& config,
                                               const std::vector<double>& ratios) {
  std::vector<SettledPoint> points;
  for (double r : ratios) {
    SimulatorConfig c = config;
    c.optimal_length_ratio = r;
    MuscleSimulator sim(muscle, c);
    SettledPoint p = settle(sim, 1.0);
    p.parameter = r;
    points.push_back(p);
  }
  return points;
}

HillComparison compare_with_hill_1d(const MuscleDefinition& muscle, const SimulatorConfig& config,
                                    const EmgFilterParams& emg, double fs,
                                    std::span<const double> samples) {
  // The 3D muscle driven as `myofemd simulate` drives it; the 1D unit by its activation.
  MuscleDriver driver(muscle, config, emg, fs);
  driver.begin_timeline(0);
  HillMuscleTendonParams hp;
  hp.hill = config.hill;
  HillMuscleTendon hill(hp);
  const double h = config.step;
  const long steps = driver.schedule().steps_covering(static_cast<long>(samples.size()));
  HillComparison r;
  size_t next = 0;
  for (long k = 0; k < steps; ++k) {
    next = driver.feed_until_due(samples, next);
    const MuscleOutputs& out = driver.step();
    r.time.push_back(out.time);
    r.excitation.push_back(out.excitation);
    r.activation.push_back(out.activation);
    r.force_3d.push_back(out.force);
    r.force_1d.push_back(hill.step(out.activation, h));
  }
  const double m3 = *std::max_element(r.force_3d.begin(), r.force_3d.end());
  const double m1 = *std::max_element(r.force_1d.begin(), r.force_1d.end());
  double s3 = 0, s1 = 0, s33 = 0, s11 = 0, s31 = 0, sq = 0;
  for (long k = 0; k < steps; ++k) {
    const double x = r.force_3d[k] / m3, y = r.force_1d[k] / m1;
    s3 += x;
    s1 += y;
    s33 += x * x;
    s11 += y * y;
    s31 += x * y;
    sq += (x - y) * (x - y);
  }
  const double n = static_cast<double>(steps);
  r.correlation = (s31 - s3 * s1 / n) / std::sqrt((s33 - s3 * s3 / n) * (s11 - s1 * s1 / n));
  r.rms_difference = std::sqrt(sq / n);
  return r;
}

}  // namespace myofem
