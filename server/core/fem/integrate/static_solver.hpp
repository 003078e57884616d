#pragma once
// Static equilibrium f_int(x) + f_ext + M g = 0 on the free nodes, by Newton-like iterations
// with the corotational tangent K(R(x)) (the rotation's own derivative is left out, as in SOFA;
// the iteration still converges to the exact equilibrium, linearly for large rotations).

#include <Eigen/Core>

#include "fem/assembly/element_assembly.hpp"
#include "fem/model/fem_state.hpp"
#include "fem/solve/linear_solver.hpp"

namespace myofem {

struct StaticOptions {
  double tolerance = 1e-9;  ///< stop at ||residual|| <= tol * (||f_ext + M g|| + ||f_int(x0)||)
  int max_iterations = 200;
  /// Add the initial-stress stiffness to the tangent (see ElementAssembly::run): without it the
  /// iteration diverges for taut tendons sagging under gravity.
  bool geometric_stiffness = true;
  /// Also keep a step that lowers the potential energy (elastic energy minus the loads' work)
  /// though it raises the residual. The energy is exact for the polar rotation; the QR frame's
  /// force is not quite its gradient, so models with it may want the residual test alone.
  bool energy_descent = true;
};

struct StaticReport {
  int iterations = 0;
  double relative_residual = 0;  ///< final, as measured by the stopping rule
  bool converged = false;
};

class StaticSolver {
 public:
  StaticSolver(const FemModel& model, std::unique_ptr<LinearSolver> solver,
               const StaticOptions& options = {});

  /// Moves the free nodes of `state` to equilibrium under node forces `external` (N, 3 x nodes),
  /// starting from state->x; fixed nodes stay where they are; velocities are zeroed.
  StaticReport solve(const Eigen::Matrix3Xd& external, FemState* state);

  /// Reaction forces (N) on the fixed nodes at the last solution, in fixed_nodes() order.
  const Eigen::Matrix3Xd& reactions() const { return reactions_; }
  Eigen::Vector3d reaction_sum(const std::vector<int>& nodes) const;

 private:
  // Residual f_int(x) + f_ext + M g on the free dofs into rhs_; returns its norm. Assembles
  // K(R) + shift M when asked.
  double residual(const Eigen::Matrix3Xd& external, const Eigen::Matrix3Xd& x, bool assemble,
                  double shift);

  // Elastic energy at x minus the work of the external and gravity forces on the free nodes (J).
  double potential_energy(const Eigen::Matrix3Xd& external, const Eigen::Matrix3Xd& x) const;

  const FemModel& model_;
  std::unique_ptr<LinearSolver> solver_;
  StaticOptions options_;
  ElementAssembly assembly_;
  Eigen::VectorXd rhs_, dx_;
  Eigen::Matrix3Xd reactions_, trial_;
};

}  // namespace myofem
