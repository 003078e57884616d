// The two-level preconditioner's parts against their definitions: the rigid-body aggregation's
// Galerkin matrix is P^T A P, restriction is P's transpose, its coarse space holds the rigid
// motions exactly, and the cycle is a symmetric positive definite operator.
#include <gtest/gtest.h>

#include <set>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "fem/assembly/element_assembly.hpp"
#include "fem/solve/two_level_cycle.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

// The paper muscle's implicit-step matrix at 10 ms (stiffness dominated, the hard case).
struct PaperMatrix {
  PaperMuscle p = make_paper_muscle();
  ElementAssembly a{*p.model};
  PaperMatrix() {
    const double h = 1e-2;
    a.run(p.model->mesh().rest, nullptr,
          {.damping = 0,
           .force = h,
           .assemble = true,
           .mass = 1 + h * 0.1,
           .stiffness = h * 0.1 + h * h});
  }
  const BlockSparseMatrix& A() const { return a.matrix(); }
  Eigen::Matrix3Xd positions() const { return p.model->free_rest_positions(); }
};

// P as a dense matrix, column by column through prolong_add.
Eigen::MatrixXd dense_prolongation(const RigidBodyAggregation& c, int rows) {
  const int coarse = 6 * c.aggregate_count();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(rows, coarse);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(coarse);
  for (int j = 0; j < coarse; ++j) {
    e.setZero();
    e(j) = 1;
    c.prolong_add(e.data(), P.col(j).data());
  }
  return P;
}

TEST(RigidBodyAggregation, AggregatesCoverTheNodesAndNoneIsEmpty) {
  PaperMatrix m;
  const RigidBodyAggregation c(m.A(), m.positions());
  ASSERT_GT(c.aggregate_count(), 0);
  // Roots with their neighbourhoods: several nodes each, far fewer aggregates than nodes.
  EXPECT_LT(c.aggregate_count(), m.A().block_rows() / 4);
  std::set<int> seen;
  for (int I = 0; I < m.A().block_rows(); ++I) {
    ASSERT_GE(c.aggregate_of(I), 0);
    ASSERT_LT(c.aggregate_of(I), c.aggregate_count());
    seen.insert(c.aggregate_of(I));
  }
  EXPECT_EQ(static_cast<int>(seen.size()), c.aggregate_count());
}

TEST(RigidBodyAggregation, GalerkinMatrixIsPTransposeAP) {
  PaperMatrix m;
  for (bool smoothed : {false, true}) {
    const RigidBodyAggregation c(m.A(), m.positions(), /*strength=*/0.0, /*hops=*/1, smoothed);
    const Eigen::MatrixXd P = dense_prolongation(c, m.A().rows());
    BlockSparseMatrix Ac = c.coarse_pattern();
    auto work = c.make_workspace();
    c.galerkin(m.A(), &Ac, work);
    const Eigen::MatrixXd ref = P.transpose() * m.A().to_dense() * P;
    EXPECT_LT((Ac.to_dense() - ref).norm(), 1e-12 * ref.norm()) << "smoothed " << smoothed;
    // Restriction is P^T.
    const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(m.A().rows(), -1, 2);
    Eigen::VectorXd rc(P.cols());
    c.restrict_to(r.data(), rc.data());
    EXPECT_LT((rc - P.transpose() * r).norm(), 1e-12 * rc.norm()) << "smoothed " << smoothed;
  }
}

TEST(RigidBodyAggregation, TentativeCoarseSpaceHoldsTheRigidMotions) {
  // A rotation about an arbitrary axis plus a translation, nodal displacements u = w x X + t:
  // the least-squares fit in range(P) (unsmoothed) reproduces it exactly.
  PaperMatrix m;
  const RigidBodyAggregation c(m.A(), m.positions());
  const Eigen::MatrixXd P = dense_prolongation(c, m.A().rows());
  const Eigen::Vector3d w(0.3, -1.1, 0.7), t(0.01, 0.02, -0.03);
  const Eigen::Matrix3Xd X = m.positions();
  Eigen::VectorXd u(m.A().rows());
  for (int I = 0; I < X.cols(); ++I) u.segment<3>(3 * I) = w.cross(X.col(I)) + t;
  const Eigen::VectorXd fit = P * (P.transpose() * P).ldlt().solve(P.transpose() * u);
  EXPECT_LT((fit - u).norm(), 1e-10 * u.norm());
}

TEST(TwoLevelCycle, IsSymmetricPositiveDefinite) {
  PaperMatrix m;
  TwoLevelCycle cycle;
  cycle.analyze(m.A(), m.positions());
  cycle.build(m.A(), {.strength = 0.2, .hops = 1, .smooth = true});
  BlockSparseMatrix Ac = cycle.coarse_space().coarse_pattern();
  auto work = cycle.coarse_space().make_workspace();
  cycle.coarse_space().galerkin(m.A(), &Ac, work);
  CholmodFactor coarse;
  coarse.analyze(Ac);
  ASSERT_TRUE(coarse.factorize(Ac));
  ASSERT_TRUE(cycle.update_smoother(m.A()));
  const int n = m.A().rows();
  const Eigen::VectorXd r1 = Eigen::VectorXd::LinSpaced(n, -1, 1).array().sin();
  const Eigen::VectorXd r2 = Eigen::VectorXd::LinSpaced(n, 0, 7).array().cos();
  Eigen::VectorXd z1(n), z2(n);
  cycle.apply(m.A(), coarse, r1.data(), z1.data(), inline_tasks());
  cycle.apply(m.A(), coarse, r2.data(), z2.data(), inline_tasks());
  // <r2, M^-1 r1> = <r1, M^-1 r2> up to the coarse solve's single precision.
  EXPECT_NEAR(r2.dot(z1), r1.dot(z2), 1e-5 * std::abs(r2.dot(z1)));
  EXPECT_GT(r1.dot(z1), 0);
  EXPECT_GT(r2.dot(z2), 0);
}

}  // namespace
}  // namespace myofem
