// The step on two threads: the fixed partitions it relies on (elements, factor ordering) hold
// their promises, and every piece gives the same bits with one thread or two.

#include <gtest/gtest.h>

#include <set>

#include "fem/assembly/element_assembly.hpp"
#include "fem/model/fem_state.hpp"
#include "fem/parallel/element_partition.hpp"
#include "fem/sparse/cholmod_factor.hpp"
#include "fem/sparse/two_way_ordering.hpp"
#include "runtime/step_threads.hpp"
#include "sim/muscle_simulator.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

TEST(ElementPartition, HalvesShareNoNodeAndEveryElementIsInOnePart) {
  const PaperMuscle p = make_paper_muscle();
  const TetMesh& mesh = p.model->mesh();
  const ElementPartition part = partition_elements(mesh);
  std::set<int> nodes[2];
  std::vector<int> seen(mesh.tet_count(), 0);
  for (int h = 0; h < 2; ++h)
    for (int e : part.halves[h]) {
      ++seen[e];
      for (int n : mesh.tets[e]) nodes[h].insert(n);
    }
  for (int e : part.separator) ++seen[e];
  for (int n : nodes[0]) EXPECT_EQ(nodes[1].count(n), 0u) << "node " << n << " in both halves";
  for (int e = 0; e < mesh.tet_count(); ++e) EXPECT_EQ(seen[e], 1) << "element " << e;
  // A cross-section's layer: each half near half the elements, the separator a few percent.
  const double n = mesh.tet_count();
  EXPECT_GT(part.halves[0].size(), 0.4 * n);
  EXPECT_GT(part.halves[1].size(), 0.4 * n);
  EXPECT_LT(part.separator.size(), 0.1 * n);
}

TEST(TwoWayOrdering, NoBlockCouplesTheTwoHalves) {
  const PaperMuscle p = make_paper_muscle();
  const BlockSparseMatrix& A = p.model->pattern();
  const std::vector<int> parts = level_set_parts(A);
  int count[3] = {0, 0, 0};
  for (int part : parts) ++count[part];
  EXPECT_GT(count[0], A.block_rows() / 3);
  EXPECT_GT(count[1], A.block_rows() / 3);
  for (int I = 0; I < A.block_rows(); ++I)
    for (int k = A.row_start()[I]; k < A.row_start()[I + 1]; ++k) {
      const int J = A.columns()[k];
      EXPECT_FALSE(parts[I] + parts[J] == 1) << "block (" << I << ", " << J << ")";
    }
  // The separator's unknowns come last, each part's in the order given.
  std::vector<int> perm(A.rows());
  for (int i = 0; i < A.rows(); ++i) perm[i] = A.rows() - 1 - i;
  const std::vector<int> ordered = order_by_parts(perm, parts);
  for (int i = 1; i < A.rows(); ++i) {
    const int a = parts[ordered[i - 1] / 3], b = parts[ordered[i] / 3];
    EXPECT_TRUE(a < b || (a == b && ordered[i - 1] > ordered[i])) << i;
  }
}

struct StrainedPaperMuscle {
  PaperMuscle p = make_paper_muscle();
  FemState s = FemState::at_rest(*p.model);
  StrainedPaperMuscle() {
    s.x.row(2) *= 1.001;
    s.x.row(0) += 1e-3 * s.x.row(2).array().sin().matrix();
    s.v.setConstant(0.01);
  }
};

TEST(TwoThreadStep, ElementPassGivesTheSameBitsOnTwoThreads) {
  StrainedPaperMuscle m;
  StepThreads two(2);
  ElementAssembly one_thread(*m.p.model), two_threads(*m.p.model);
  two_threads.set_tasks(two);
  for (int repeat = 0; repeat < 20; ++repeat) {
    one_thread.run(m.s.x, &m.s.v,
                   {.damping = 0.101,
                    .force = 1e-3,
                    .assemble = true,
                    .mass = 1.0001,
                    .stiffness = 1e-4 + 1e-6});
    two_threads.run(m.s.x, &m.s.v,
                    {.damping = 0.101,
                     .force = 1e-3,
                     .assemble = true,
                     .mass = 1.0001,
                     .stiffness = 1e-4 + 1e-6});
    ASSERT_EQ(one_thread.forces(), two_threads.forces());
    ASSERT_EQ(one_thread.matrix().values(), two_threads.matrix().values());
  }
}

TEST(TwoThreadStep, FloatFactorSolveSplitsAndGivesTheSameBitsOnTwoThreads) {
  StrainedPaperMuscle m;
  ElementAssembly a(*m.p.model);
  a.run(m.s.x, &m.s.v,
        {.damping = 0.101,
         .force = 1e-3,
         .assemble = true,
         .mass = 1.0001,
         .stiffness = 1e-4 + 1e-6});
  CholmodFactor factor;
  factor.analyze(a.matrix());
  ASSERT_TRUE(factor.factorize(a.matrix()));
  const int n = a.matrix().rows();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  Eigen::VectorXd x_double(n), x_one(n), x_two(n), ax(n);
  factor.solve(b.data(), x_double.data());
  factor.solve_single(b.data(), x_one.data());
  // Most of the factor lies below the separator, dealt evenly to the two groups.
  EXPECT_GT(factor.single().parallel_share(), 0.7);
  EXPECT_LT(factor.single().larger_group_share(), 0.65);
  StepThreads two(2);
  for (int repeat = 0; repeat < 50; ++repeat) {
    factor.solve_single(b.data(), x_two.data(), two);
    ASSERT_EQ(x_one, x_two) << "repeat " << repeat;
  }
  // Float accuracy against the double solve, and a true solve of A x = b.
  EXPECT_LT((x_two - x_double).norm(), 1e-4 * x_double.norm());
  a.matrix().multiply(x_double.data(), ax.data());
  EXPECT_LT((ax - b).norm(), 1e-9 * b.norm());
}

void expect_same_bits_on_one_thread_and_two(
    const SimulatorConfig& config, const MuscleDefinition& muscle = make_paper_definition()) {
  MuscleSimulator one(muscle, config), two(muscle, config);
  StepThreads threads(2);
  two.set_tasks(threads);
  // Two onsets and a release (refreshes happen): 250 steps, not 400, for the sanitizer runs.
  for (int k = 0; k < 250; ++k) {
    const double u = k % 200 < 100 ? 1.0 : 0.1;
    const MuscleOutputs& a = one.step(u);
    const MuscleOutputs& b = two.step(u);
    ASSERT_TRUE(a.report.ok);
    ASSERT_EQ(a.force, b.force) << "step " << k;
    ASSERT_EQ(a.report.solve.iterations, b.report.solve.iterations) << "step " << k;
  }
  EXPECT_EQ(one.state().x, two.state().x);
  EXPECT_EQ(one.state().v, two.state().v);
  EXPECT_GT(one.outputs().force, 0.0);
  EXPECT_GT(one.background().counts().refreshes, 1);  // refreshed after the first factor
}

TEST(TwoThreadStep, MuscleWithFibersStepsTheSameBitsOnOneThreadAndTwo) {
  expect_same_bits_on_one_thread_and_two({});
}

// The nodal volume term's passes run on the element partition's halves too.
TEST(TwoThreadStep, NearlyIncompressibleMuscleStepsTheSameBitsOnOneThreadAndTwo) {
  RegionMaterials materials = paper_materials();
  materials.muscle.model = MaterialModel::kNearlyIncompressible;
  materials.muscle.poisson_ratio = 0.4995;
  expect_same_bits_on_one_thread_and_two({}, make_paper_definition(1, materials));
}

TEST(TwoThreadStep, TwoLevelSolverStepsTheSameBitsOnOneThreadAndTwo) {
  SimulatorConfig config;
  config.solver = SolverKind::kPcgTwoLevel;
  config.pcg.two_level.refresh_growth = 1;  // its coarse factor refreshed too
  expect_same_bits_on_one_thread_and_two(config);
}

}  // namespace
}  // namespace myofem
