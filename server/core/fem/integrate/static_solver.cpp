#include "fem/integrate/static_solver.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace myofem {

StaticSolver::StaticSolver(const FemModel& model, std::unique_ptr<LinearSolver> solver,
                           const StaticOptions& options)
    : model_(model), solver_(std::move(solver)), options_(options), assembly_(model) {
  if (!solver_) throw std::invalid_argument("StaticSolver: no linear solver");
  rhs_.setZero(model.free_dof_count());
  dx_.setZero(model.free_dof_count());
  reactions_.setZero(3, static_cast<int>(model.fixed_nodes().size()));
  solver_->set_node_positions(model.free_rest_positions());
  solver_->analyze(assembly_.system());
}

double StaticSolver::residual(const Eigen::Matrix3Xd& external, const Eigen::Matrix3Xd& x,
                              bool assemble, double shift) {
  assembly_.run(x, nullptr,
                {.assemble = assemble,
                 .mass = shift,
                 .stiffness = 1.0,
                 .geometric = options_.geometric_stiffness});
  const auto& f = assembly_.forces();
  const auto& g = model_.gravity_forces();
  const auto& free = model_.free_nodes();
  for (size_t I = 0; I < free.size(); ++I) {
    const int node = free[I];
    rhs_.segment<3>(3 * I) = f.col(node) + external.col(node) + g.col(node);
  }
  // Sliding nodes: only the residual in their allowed directions counts.
  for (const SlidingNode& sn : model_.sliding_nodes()) {
    auto r = rhs_.segment<3>(3 * model_.free_index(sn.node));
    r = (sn.allowed * r).eval();
  }
  return rhs_.norm();
}

double StaticSolver::potential_energy(const Eigen::Matrix3Xd& external,
                                      const Eigen::Matrix3Xd& x) const {
  double work = 0;
  for (int node : model_.free_nodes())
    work += (external.col(node) + model_.gravity_forces().col(node)).dot(x.col(node));
  return assembly_.elastic_energy(x) - work;
}

StaticReport StaticSolver::solve(const Eigen::Matrix3Xd& external, FemState* s) {
  StaticReport report;
  const auto& free = model_.free_nodes();
  const auto& g = model_.gravity_forces();
  s->v.setZero();

  // Scale of the problem: the load on the free nodes plus the internal force at the start
  // (fixed nodes moved away from rest load the free ones through f_int).
  residual(external, s->x, false, 0.0);
  double load = 0, internal = 0;
  for (int node : free) {
    load += (external.col(node) + g.col(node)).squaredNorm();
    internal += assembly_.forces().col(node).squaredNorm();
  }
  const double scale = std::sqrt(load) + std::sqrt(internal);

  // Pseudo-transient continuation (Kelley & Keyes 1998): solve (K(R) + shift M) dx = r, keep
  // the step only if it lowers the residual, else raise the shift (a shorter, more damped
  // step); lower it again after each success. With shift = 0 this is the plain corotational
  // iteration; the shift rescues it where the tangent, which leaves out the rotation's
  // derivative, overshoots (compressed, rotating regions).
  double shift = 0.0, shift0 = 0.0;
  for (int it = 0; it < options_.max_iterations; ++it) {
    const double r0 = residual(external, s->x, true, shift);
    report.relative_residual = scale > 0 ? r0 / scale : 0.0;
    report.iterations = it;
    if (report.relative_residual <= options_.tolerance) {
      report.converged = true;
      break;
    }
    const BlockSparseMatrix& A = assembly_.finish_system(rhs_.data());
    if (shift0 == 0.0) {
      // Stiffness-to-mass ratio of the assembled system (1/s^2).
      double k = 0, m = 0;
      for (int I = 0; I < A.block_rows(); ++I) k += A.block(A.diagonal(I)).trace();
      for (double c : model_.mass_coefficients()) m += 3 * c;
      shift0 = 1e-5 * k / std::max(m, 1e-300);
    }
    dx_.setZero();
    const SolveReport sr = solver_->solve(A, rhs_.data(), dx_.data());
    if (!sr.refactored && !sr.ok && !(sr.relative_residual < 1e-3)) break;
    if (sr.refactored && !sr.ok) {
      // Not positive definite (compression makes the geometric term indefinite): damp more.
      shift = shift > 0 ? 4 * shift : shift0;
      continue;
    }
    // Backtracking: the full step, then half and a quarter of it, kept if it lowers the
    // residual or the potential energy. The energy is the test a nearly incompressible solid
    // needs: a Newton step's infinitesimal rotations change volumes at second order, which its
    // bulk modulus turns into a residual far above a small load's (a cantilever: 75 times),
    // though the step is the right one and lowers the energy.
    // The energies are computed only when the residual test fails (they cost an element pass).
    double energy = std::numeric_limits<double>::quiet_NaN();
    const auto lowers_energy = [&](const Eigen::Matrix3Xd& x) {
      if (!options_.energy_descent) return false;
      if (std::isnan(energy)) energy = potential_energy(external, s->x);
      return potential_energy(external, x) < energy;
    };
    bool accepted = false;
    for (double alpha : {1.0, 0.5, 0.25}) {
      trial_ = s->x;
      for (size_t I = 0; I < free.size(); ++I) trial_.col(free[I]) += alpha * dx_.segment<3>(3 * I);
      const double r1 = residual(external, trial_, false, 0.0);
      if (std::isfinite(r1) && (r1 < r0 || lowers_energy(trial_))) {
        s->x.swap(trial_);
        accepted = true;
        break;
      }
    }
    if (accepted) {
      shift = shift < 4 * shift0 ? 0.0 : shift / 4;
    } else {
      shift = shift > 0 ? 4 * shift : shift0;
    }
  }
  residual(external, s->x, false, 0.0);
  const auto& f = assembly_.forces();
  const auto& fixed = model_.fixed_nodes();
  for (size_t i = 0; i < fixed.size(); ++i) {
    const int node = fixed[i];
    reactions_.col(i) = -(f.col(node) + external.col(node) + g.col(node));
  }
  return report;
}

Eigen::Vector3d StaticSolver::reaction_sum(const std::vector<int>& nodes) const {
  return sum_over_fixed(model_, reactions_, nodes);
}

}  // namespace myofem
