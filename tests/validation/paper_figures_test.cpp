// The paper's figures as assertions (Berranen et al. Fig. 3-6), on the same experiment code
// `myofemd paper` runs, with fewer points.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "formats/emg_recording.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "setup/simulation_config.hpp"
#include "sim/paper_experiments.hpp"
#include "sim/paper_muscle.hpp"
#include "validation/paper_config.hpp"

namespace myofem {
namespace {

SimulatorConfig statics() { return test::paper_config_without_gravity(0.005); }

void expect_on_gaussian(const std::vector<SettledPoint>& pts, double b, const char* method) {
  for (const SettledPoint& p : pts) {
    ASSERT_TRUE(p.settled) << method << " " << p.parameter;
    const double norm = p.contractile_force / (p.activation * 1000.0);
    EXPECT_NEAR(norm, std::exp(-std::pow(p.strain_mean / b, 2)), 0.02)
        << method << " parameter " << p.parameter << " strain " << p.strain_mean;
  }
}

TEST(PaperFigures, Fig3ForceLengthFollowsTheGaussianWithin2Percent) {
  const SimulatorConfig c = statics();
  // Ends moved: full activation on the ascending limb; a = 0.1 past the peak, where the uniform
  // state at full activation is unstable (Fce is proportional to a).
  expect_on_gaussian(sweep_initial_length(make_paper_definition(), c, {0.9, 0.95, 1.0}, 1.0),
                     c.hill.fl_width, "ends");
  expect_on_gaussian(sweep_initial_length(make_paper_definition(), c, {1.05, 1.1}, 0.1),
                     c.hill.fl_width, "ends");
  // Optimal length set apart from the rest length: the whole curve, eps from -0.39 to +0.66.
  const auto up = sweep_optimal_length(make_paper_definition(), c, {1.2, 1.6});
  expect_on_gaussian(up, c.hill.fl_width, "optimal");
  EXPECT_LT(up.back().strain_mean, -0.35);
  SimulatorConfig low = c;
  std::vector<SettledPoint> down;
  for (double r : {0.6, 0.8}) {
    low.optimal_length_ratio = r;
    MuscleSimulator sim(make_paper_definition(), low);
    down.push_back(settle(sim, 0.1));
  }
  expect_on_gaussian(down, c.hill.fl_width, "optimal, descending");
  EXPECT_GT(down.front().strain_mean, 0.6);
}

TEST(PaperFigures, Fig5PassiveForceIsZeroAtNaturalLengthAndGrowsBeyond) {
  const SimulatorConfig c = statics();
  const std::vector<double> lengths = {0.96, 1.0, 1.02, 1.05, 1.1};
  const auto passive = sweep_initial_length(make_paper_definition(), c, lengths, 0.0);
  const auto total = sweep_initial_length(make_paper_definition(), c, {1.02}, 1.0);
  EXPECT_NEAR(passive[1].tendon_force, 0.0, 1e-6);
  for (size_t i = 1; i < passive.size(); ++i) {
    ASSERT_TRUE(passive[i].settled);
    EXPECT_GT(passive[i].tendon_force, passive[i - 1].tendon_force) << lengths[i];
  }
  // Shorter than natural, the linear solid held at both ends pushes back (the model's answer).
  EXPECT_LT(passive[0].tendon_force, 0.0);
  // Active = total - passive at the same length (the experimental definition): beyond the
  // natural length the total carries the passive force on top of it.
  ASSERT_TRUE(total[0].settled);
  const double active = total[0].tendon_force - passive[2].tendon_force;
  EXPECT_GE(total[0].tendon_force, active);
  EXPECT_GT(active, 800.0);
}

TEST(PaperFigures, Fig6ThreeDimensionalForceFollowsTheHillModel) {
  io::RunConfig cfg = io::load_run_config(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml");
  const io::EmgRecording rec =
      io::read_emg(std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv");
  cfg.emg.mvc = calibrate_mvc(cfg.emg, rec.sample_rate_hz, rec.data[0], 0, rec.sample_count());
  const HillComparison r = compare_with_hill_1d(make_paper_definition(), cfg.sim, cfg.emg,
                                                rec.sample_rate_hz, rec.data[0]);
  EXPECT_GE(r.correlation, 0.9);
  EXPECT_LT(r.rms_difference, 0.1);
  RecordProperty("correlation", std::to_string(r.correlation));
}

// Fig. 4 with the nearly incompressible belly: at full activation the muscle keeps its volume
// (the paper's corotational solid loses 1.5 %), and the belly thickens as it shortens, by what
// volume conservation predicts from the shortening.
TEST(PaperFigures, Fig4NearlyIncompressibleBellyKeepsItsVolumeAndThickens) {
  const SimulatorConfig c = statics();
  const FusiformMuscle shape = make_fusiform_muscle();
  // Belly length (m): between the centres of its two junction sections.
  const auto belly_length = [&](const Eigen::Matrix3Xd& x) {
    return (x.col(shape.node(shape.last_belly_section, 0)) -
            x.col(shape.node(shape.first_belly_section, 0)))
        .norm();
  };
  RegionMaterials kept = paper_materials();
  kept.muscle.model = MaterialModel::kNearlyIncompressible;
  kept.muscle.poisson_ratio = 0.4995;
  MuscleSimulator incompressible(make_paper_definition(1, kept), c);
  const double rest_radius = max_belly_radius(incompressible);
  const double rest_length = belly_length(incompressible.state().x);
  const SettledPoint full = settle(incompressible, 1.0);
  ASSERT_TRUE(full.settled);
  EXPECT_GE(full.volume_ratio, 0.995);
  // Volume kept, a belly shortened to l / l0 has a mean cross-section l0 / l times its own: a
  // uniformly thickening belly's radius grows by sqrt(l0 / l). The largest radius, in the
  // middle, grows less than that (0.94 % against 1.70 % here): the curved outer fibers' tension
  // presses the middle inward, and the volume goes toward the thinner ends. It must still grow
  // by a good part of it, where the paper's solid hardly grows at all.
  const double shortening = belly_length(incompressible.state().x) / rest_length;
  ASSERT_LT(shortening, 0.99);
  const double predicted = 1.0 / std::sqrt(shortening) - 1.0;
  const double grown = full.max_belly_radius / rest_radius - 1.0;
  EXPECT_GE(grown, 0.4 * predicted) << "belly length ratio " << shortening;
  EXPECT_LE(grown, predicted) << "belly length ratio " << shortening;
  // The paper's solid at the same activation: the volume falls, the belly hardly grows.
  MuscleSimulator corotational(make_paper_definition(), c);
  const SettledPoint lost = settle(corotational, 1.0);
  EXPECT_LT(lost.volume_ratio, 0.99);
  EXPECT_LT(lost.max_belly_radius / rest_radius - 1.0, 0.25 * grown);
  std::printf(
      "Fig. 4 at a = 1: V/V0 %.5f (corotational %.5f), belly radius +%.2f %% (predicted "
      "+%.2f %%, corotational +%.2f %%), belly length ratio %.4f\n",
      full.volume_ratio, lost.volume_ratio, 100 * grown, 100 * predicted,
      100 * (lost.max_belly_radius / rest_radius - 1.0), shortening);
}

}  // namespace
}  // namespace myofem
