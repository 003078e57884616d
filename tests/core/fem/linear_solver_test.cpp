#include "fem/solve/linear_solver.hpp"

#include <gtest/gtest.h>

#include "fem/assembly/element_assembly.hpp"
#include "fem/integrate/implicit_euler.hpp"
#include "fem/sparse/cholmod_factor.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

// The paper muscle's first implicit-step system (h = 1 ms), with a right-hand side from gravity
// and a pull on the distal belly junction.
struct PaperSystem {
  PaperMuscle p = make_paper_muscle();
  ElementAssembly a{*p.model};
  Eigen::VectorXd b;
  PaperSystem() {
    const double h = 1e-3;
    const FemModel& m = *p.model;
    a.run(m.mesh().rest, nullptr,
          {.damping = 0,
           .force = h,
           .assemble = true,
           .mass = 1 + h * 0.1,
           .stiffness = h * 0.1 + h * h});
    b.resize(m.free_dof_count());
    for (size_t I = 0; I < m.free_nodes().size(); ++I) {
      const int n = m.free_nodes()[I];
      b.segment<3>(3 * I) = h * m.gravity_forces().col(n);
      if (m.mesh().rest(2, n) > 0.159) b(3 * I + 2) -= h * 10.0;
    }
  }
};

// One solve of `sys` from x = 0 by a fresh solver of `kind`, given the node positions.
SolveReport solve_from_rest(const PaperSystem& sys, SolverKind kind, double tolerance,
                            Eigen::VectorXd* x) {
  auto solver = make_linear_solver(kind, {.tolerance = tolerance, .max_iterations = 20000});
  solver->set_node_positions(sys.p.model->free_rest_positions());
  solver->analyze(sys.a.matrix());
  *x = Eigen::VectorXd::Zero(sys.a.matrix().rows());
  return solver->solve(sys.a.matrix(), sys.b.data(), x->data());
}

TEST(LinearSolver, BlockMultiplyMatchesTheDenseMatrix) {
  PaperSystem sys;
  const BlockSparseMatrix& A = sys.a.matrix();
  Eigen::VectorXd y(A.rows());
  A.multiply(sys.b.data(), y.data());
  const Eigen::VectorXd ref = A.to_dense() * sys.b;
  EXPECT_LT((y - ref).norm(), 1e-12 * ref.norm());
}

TEST(LinearSolver, AllSolversAgreeWithinTheirTolerances) {
  PaperSystem sys;
  const BlockSparseMatrix& A = sys.a.matrix();
  const Eigen::MatrixXd dense = A.to_dense();
  // Reference: the direct solve, checked on its own residual.
  Eigen::VectorXd exact = Eigen::VectorXd::Zero(A.rows());
  {
    auto direct = make_linear_solver(SolverKind::kCholmod);
    direct->analyze(A);
    direct->solve(A, sys.b.data(), exact.data());
    ASSERT_LT((dense * exact - sys.b).norm(), 1e-12 * sys.b.norm());
  }
  for (SolverKind kind : {SolverKind::kCholmod, SolverKind::kPcgFactor, SolverKind::kPcgJacobi,
                          SolverKind::kPcgTwoLevel}) {
    Eigen::VectorXd x;
    const SolveReport r = solve_from_rest(sys, kind, /*tolerance=*/1e-10, &x);
    ASSERT_TRUE(r.ok) << to_string(kind);
    const double true_residual = (dense * x - sys.b).norm() / sys.b.norm();
    EXPECT_LT(true_residual, 2e-10) << to_string(kind);
    EXPECT_LT((x - exact).norm(), 1e-6 * exact.norm()) << to_string(kind);
    EXPECT_GE(r.iterations, 1);
  }
}

TEST(LinearSolver, FactorPreconditionedCgIsWarmAndFast) {
  PaperSystem sys;
  const BlockSparseMatrix& A = sys.a.matrix();
  auto solver = make_linear_solver(SolverKind::kPcgFactor);
  solver->analyze(A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  const SolveReport first = solver->solve(A, sys.b.data(), x.data());
  EXPECT_TRUE(first.refactored);
  EXPECT_LE(first.iterations, 2);  // its preconditioner is this very matrix's factor
  // Warm start from the solution: nothing left to do.
  const SolveReport again = solver->solve(A, sys.b.data(), x.data());
  EXPECT_FALSE(again.refactored);
  EXPECT_EQ(again.iterations, 0);
  EXPECT_LE(again.relative_residual, 1e-6);
}

TEST(LinearSolver, SinglePrecisionFactorSolveApproximatesTheDoubleSolve) {
  PaperSystem sys;
  const BlockSparseMatrix& A = sys.a.matrix();
  CholmodFactor f;
  f.analyze(A);
  ASSERT_TRUE(f.factorize(A));
  Eigen::VectorXd xd(A.rows()), xs(A.rows());
  f.solve(sys.b.data(), xd.data());
  f.solve_single(sys.b.data(), xs.data());
  const double err = (xs - xd).norm() / xd.norm();
  EXPECT_LT(err, 1e-3);  // float factor: good enough to precondition
  EXPECT_GT(err, 0.0);   // and really the float path
}

TEST(LinearSolver, NamesRoundTripAndUnknownNamesAreRejected) {
  for (SolverKind k : {SolverKind::kCholmod, SolverKind::kPcgJacobi, SolverKind::kPcgFactor,
                       SolverKind::kPcgTwoLevel})
    EXPECT_EQ(solver_kind_from_string(to_string(k)), k);
  try {
    solver_kind_from_string("lu");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("accepted are cholmod, pcg-jacobi, pcg-factor"),
              std::string::npos);
  }
  EXPECT_THROW(make_linear_solver(SolverKind::kPcgJacobi, {.tolerance = 0}), std::invalid_argument);
  EXPECT_THROW(make_linear_solver(SolverKind::kPcgTwoLevel, {.two_level = {.hops = 0}}),
               std::invalid_argument);
  EXPECT_THROW(make_linear_solver(SolverKind::kPcgTwoLevel, {.two_level = {.refresh_growth = 0.5}}),
               std::invalid_argument);
  EXPECT_NO_THROW(
      make_linear_solver(SolverKind::kPcgTwoLevel, {.two_level = {.refresh_growth = 0}}));
}

TEST(LinearSolver, CholmodAndPcgGiveTheSameStep) {
  // One full implicit step of the paper muscle under contraction with each solver at the
  // default tolerance: the resulting states agree to the accuracy the tolerance implies.
  std::vector<Eigen::Matrix3Xd> results;
  for (SolverKind kind : {SolverKind::kCholmod, SolverKind::kPcgFactor, SolverKind::kPcgJacobi,
                          SolverKind::kPcgTwoLevel}) {
    PaperMuscle p = make_paper_muscle();
    ImplicitEulerStepper stepper(*p.model, make_linear_solver(kind, {.max_iterations = 20000}));
    FemState s = FemState::at_rest(*p.model);
    Eigen::Matrix3Xd load = Eigen::Matrix3Xd::Zero(3, p.model->node_count());
    for (int i = 0; i < p.muscle.points_per_section; ++i) {
      load(2, p.muscle.node(p.muscle.first_belly_section, i)) = 10.0;
      load(2, p.muscle.node(p.muscle.last_belly_section, i)) = -10.0;
    }
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(stepper.step(1e-3, load, &s).ok) << to_string(kind);
    results.push_back(s.v);
  }
  const double scale = results[0].norm();
  ASSERT_GT(scale, 0);
  EXPECT_LT((results[1] - results[0]).norm(), 1e-4 * scale);
  EXPECT_LT((results[2] - results[0]).norm(), 1e-4 * scale);
  EXPECT_LT((results[3] - results[0]).norm(), 1e-4 * scale);
}

TEST(LinearSolver, TwoLevelNeedsTheNodePositions) {
  PaperSystem sys;
  auto solver = make_linear_solver(SolverKind::kPcgTwoLevel);
  try {
    solver->analyze(sys.a.matrix());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("set_node_positions"), std::string::npos) << e.what();
  }
}

TEST(LinearSolver, TwoLevelCutsJacobisIterationsTenfold) {
  // The paper muscle's 1 ms system from rest: the two-level cycle against block Jacobi, both
  // to 1e-8. With fibers at 10 ms steps, `bench/scaling --solver pcg-jacobi` and `--solver
  // pcg-two-level` took 1126 and 29.6 iterations per step.
  PaperSystem sys;
  Eigen::VectorXd x;
  const SolveReport jacobi = solve_from_rest(sys, SolverKind::kPcgJacobi, 1e-8, &x);
  const SolveReport two_level = solve_from_rest(sys, SolverKind::kPcgTwoLevel, 1e-8, &x);
  ASSERT_TRUE(jacobi.ok && two_level.ok);
  EXPECT_LT(10 * two_level.iterations, jacobi.iterations)
      << jacobi.iterations << " vs " << two_level.iterations;
}

}  // namespace
}  // namespace myofem
