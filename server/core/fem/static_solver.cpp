#include "fem/static_solver.hpp"

#include <cmath>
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
  solver_->analyze(model.pattern());
}

StaticReport StaticSolver::solve(const Eigen::Matrix3Xd& external, FemState* s) {
  StaticReport report;
  const auto& free = model_.free_nodes();
  const auto& g = model_.gravity_forces();
  s->v.setZero();
  double scale = 0;
  for (int it = 0; it <= options_.max_iterations; ++it) {
    const bool last = it == options_.max_iterations;
    assembly_.run(s->x, nullptr, 0.0, 1.0, !last, 0.0, 1.0);
    const auto& f = assembly_.forces();
    for (size_t I = 0; I < free.size(); ++I) {
      const int node = free[I];
      rhs_.segment<3>(3 * I) = f.col(node) + external.col(node) + g.col(node);
    }
    if (it == 0) {
      double load = 0, internal = 0;
      for (int node : free) {
        load += (external.col(node) + g.col(node)).squaredNorm();
        internal += f.col(node).squaredNorm();
      }
      // Fixed nodes moved away from rest load the free ones through f_int, external forces
      // directly: either sets the scale.
      scale = std::sqrt(load) + std::sqrt(internal);
    }
    report.relative_residual = scale > 0 ? rhs_.norm() / scale : 0.0;
    report.iterations = it;
    if (report.relative_residual <= options_.tolerance) {
      report.converged = true;
      break;
    }
    if (last) break;
    dx_.setZero();
    const SolveReport sr = solver_->solve(assembly_.matrix(), rhs_.data(), dx_.data());
    if (!sr.ok && sr.relative_residual > 1e-3) break;
    for (size_t I = 0; I < free.size(); ++I) s->x.col(free[I]) += dx_.segment<3>(3 * I);
  }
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
