#include "fem/integrate/implicit_euler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace myofem {

ImplicitEulerStepper::ImplicitEulerStepper(const FemModel& model,
                                           std::unique_ptr<LinearSolver> solver,
                                           const StepperOptions& options)
    : model_(model), solver_(std::move(solver)), options_(options), assembly_(model) {
  if (!solver_) throw std::invalid_argument("ImplicitEulerStepper: no linear solver");
  if (options_.newton_iterations < 0)
    throw std::invalid_argument("fem.newton_iterations must be >= 0");
  if (!(options_.newton_tolerance > 0))
    throw std::invalid_argument("fem.newton_tolerance must be > 0");
  const int n = model.node_count();
  rhs_ = Eigen::VectorXd::Zero(model.free_dof_count());
  dv_ = Eigen::VectorXd::Zero(model.free_dof_count());
  correction_ = Eigen::VectorXd::Zero(model.free_dof_count());
  dv_prev_ = Eigen::VectorXd::Zero(model.free_dof_count());
  guess_ = Eigen::VectorXd::Zero(model.free_dof_count());
  dv_prev2_ = Eigen::VectorXd::Zero(model.free_dof_count());
  v_start_.setZero(3, n);
  x_start_.setZero(3, n);
  w_.setZero(3, n);
  reactions_.setZero(3, static_cast<int>(model.fixed_nodes().size()));
  field_forces_.setZero(3, n);
  solver_->set_node_positions(model.free_rest_positions());
  // The nearly incompressible volume tangent couples whole patches: a solver that can applies it
  // matrix-free, so the step assembles and multiplies only the tets' pattern (paper muscle:
  // docs/performance.md, "Nearly incompressible tissue: what it costs").
  if (!assembly_.volume_term().empty() && model.sliding_nodes().empty() &&
      solver_->takes_matrix_free_term()) {
    assembly_.keep_volume_tangent_apart();
    solver_->set_matrix_free_term(assembly_.volume_term(), model.full_pattern());
  }
  solver_->analyze(assembly_.system());
}

void ImplicitEulerStepper::gather_rhs(double h, const Eigen::Matrix3Xd& external) {
  const auto& f = assembly_.forces();
  const auto& g = model_.gravity_forces();
  const auto& free = model_.free_nodes();
  for (size_t I = 0; I < free.size(); ++I) {
    const int node = free[I];
    rhs_.segment<3>(3 * I) = f.col(node) + h * (external.col(node) + g.col(node));
  }
}

StepReport ImplicitEulerStepper::step(double h, const Eigen::Matrix3Xd& external, FemState* s,
                                      ForceField* field) {
  const FemOptions& o = model_.options();
  const double mass_scale = 1.0 + h * o.rayleigh_mass;
  const double stiffness_scale = h * o.rayleigh_stiffness + h * h;
  const auto& free = model_.free_nodes();
  StepReport report;
  x_start_ = s->x;
  v_start_ = s->v;

  // Linearised step: h f(x, v) - h^2 K v = h [-R K0 (R^T (x + (beta + h) v) - x0)] - h alpha M v
  // + h (external + gravity).
  assembly_.run(s->x, &s->v,
                {.damping = o.rayleigh_stiffness + h,
                 .force = h,
                 .assemble = true,
                 .mass = mass_scale,
                 .stiffness = stiffness_scale});
  assembly_.subtract_mass_times(s->v, h * o.rayleigh_mass);
  // The field linearised the same way: h f - h^2 K v in the rhs, h^2 K + h D in the matrix.
  if (field != nullptr)
    field->contribute(s->x, s->v, {.force = h, .kv = h * h, .k = h * h, .d = h},
                      &assembly_.forces(), &assembly_.matrix());
  gather_rhs(h, external);
  const BlockSparseMatrix& A = assembly_.finish_system(rhs_.data());
  // Initial guess: dv extrapolated quadratically from the last three steps; CG then starts
  // close (paper muscle: 3.55 CG iterations per step from the last dv, 1.84 with linear,
  // 0.94 with quadratic extrapolation). A direct solver ignores it.
  guess_ = 3.0 * dv_ - 3.0 * dv_prev_ + dv_prev2_;
  dv_prev2_ = dv_prev_;
  dv_prev_ = dv_;
  dv_ = guess_;
  report.solve = solver_->solve(A, rhs_.data(), dv_.data());
  for (size_t I = 0; I < free.size(); ++I) {
    const int node = free[I];
    s->v.col(node) += dv_.segment<3>(3 * I);
    s->x.col(node) = x_start_.col(node) + h * s->v.col(node);
  }
  // Fixed nodes at their prescribed velocity (a support's zero leaves x as it is, bit for bit).
  for (int node : model_.fixed_nodes()) s->x.col(node) = x_start_.col(node) + h * s->v.col(node);

  // Newton: G(v') = M (v' - v_n) - h f(x_n + h v', v') = 0 with the same tangent.
  for (int it = 0; it < options_.newton_iterations && report.solve.ok; ++it) {
    assembly_.run(s->x, &s->v,
                  {.damping = o.rayleigh_stiffness,
                   .force = h,
                   .assemble = true,
                   .mass = mass_scale,
                   .stiffness = stiffness_scale});
    w_ = mass_scale * s->v - v_start_;
    assembly_.subtract_mass_times(w_, 1.0);
    if (field != nullptr)
      field->contribute(s->x, s->v, {.force = h, .kv = 0.0, .k = h * h, .d = h},
                        &assembly_.forces(), &assembly_.matrix());
    gather_rhs(h, external);
    const BlockSparseMatrix& J = assembly_.finish_system(rhs_.data());
    correction_.setZero();
    const int before = report.solve.iterations;
    report.solve = solver_->solve(J, rhs_.data(), correction_.data());
    report.solve.iterations += before;
    ++report.newton_iterations;
    double dvn = 0, vn = 0;
    for (size_t I = 0; I < free.size(); ++I) {
      const int node = free[I];
      s->v.col(node) += correction_.segment<3>(3 * I);
      s->x.col(node) = x_start_.col(node) + h * s->v.col(node);
      vn += s->v.col(node).squaredNorm();
    }
    dvn = correction_.squaredNorm();
    if (std::sqrt(dvn) <= options_.newton_tolerance * (std::sqrt(vn) + 1e-12)) break;
  }
  compute_reactions(h, external, *s, field);
  report.inverted_elements = assembly_.count_inverted(s->x);
  report.ok =
      report.solve.ok && s->x.allFinite() && s->v.allFinite() && report.inverted_elements == 0;
  return report;
}

void ImplicitEulerStepper::compute_reactions(double h, const Eigen::Matrix3Xd& external,
                                             const FemState& s, ForceField* field) {
  const FemOptions& o = model_.options();
  // Internal force at the end of the step, on the elements that touch a support: elastic,
  // stiffness damping, and -M (alpha v + a) for the mass-coupled terms (zero at fixed nodes for a
  // lumped mass).
  assembly_.run_subset(model_.boundary_elements(), s.x, &s.v, o.rayleigh_stiffness);
  if (model_.options().mass == MassKind::kConsistent) {
    w_ = o.rayleigh_mass * s.v + (s.v - v_start_) / h;
    auto& f = assembly_.forces();
    for (int e : model_.boundary_elements()) {
      const Tet& t = model_.mesh().tets[e];
      Eigen::Matrix<double, 3, 4> fe = Eigen::Matrix<double, 3, 4>::Zero();
      model_.add_element_mass_times(e, gather(w_, t), 1.0, &fe);
      for (int k = 0; k < 4; ++k) f.col(t[k]) += fe.col(k);
    }
  }
  if (field != nullptr) {
    field_forces_.setZero();
    field->contribute(s.x, s.v, {.force = 1.0}, &field_forces_, nullptr);
  }
  const auto& f = assembly_.forces();
  const auto& g = model_.gravity_forces();
  const auto& fixed = model_.fixed_nodes();
  for (size_t i = 0; i < fixed.size(); ++i) {
    const int node = fixed[i];
    reactions_.col(i) = -(f.col(node) + external.col(node) + g.col(node));
    if (field != nullptr) reactions_.col(i) -= field_forces_.col(node);
  }
}

Eigen::Vector3d ImplicitEulerStepper::reaction_sum(const std::vector<int>& nodes) const {
  return sum_over_fixed(model_, reactions_, nodes);
}

void ImplicitEulerStepper::reset() {
  dv_.setZero();
  dv_prev_.setZero();
  dv_prev2_.setZero();
  guess_.setZero();
  solver_->reset();
}

ImplicitEulerStepper::Memory ImplicitEulerStepper::memory() const {
  return {.dv = dv_, .dv_prev = dv_prev_, .dv_prev2 = dv_prev2_, .solver = solver_->memory()};
}

void ImplicitEulerStepper::restore(const Memory& m) {
  if (m.dv.size() != dv_.size() || m.dv_prev.size() != dv_.size() ||
      m.dv_prev2.size() != dv_.size())
    throw std::invalid_argument("ImplicitEulerStepper::restore: a memory of " +
                                std::to_string(m.dv.size()) + " free dofs, the model has " +
                                std::to_string(dv_.size()));
  dv_ = m.dv;
  dv_prev_ = m.dv_prev;
  dv_prev2_ = m.dv_prev2;
  solver_->restore(m.solver);
}

}  // namespace myofem
