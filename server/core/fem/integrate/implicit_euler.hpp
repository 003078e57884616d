#pragma once
// Backward Euler linearised once per step, as SOFA's EulerImplicitSolver:
//   (M + h C + h^2 K(R)) dv = h (f(x, v) - h K(R) v),   v += dv,   x += h v,
// with C = alpha M + beta K(R) and f the total force (elastic, damping, gravity, external).
// Optional Newton iterations then re-linearise at the new state and solve
//   M (v' - v_n) = h f(x_n + h v', v')
// to the stated tolerance. Fixed nodes are eliminated: each moves with the velocity the state
// holds for it at the start of the step (zero for a support; a driven attachment's prescribed
// velocity), x += h v, which enters the step through f(x + (beta + h) v) as the free nodes' do,
// and their reaction forces are computed from the end-of-step state.

#include <memory>

#include <Eigen/Core>

#include "fem/assembly/element_assembly.hpp"
#include "fem/model/fem_model.hpp"
#include "fem/model/fem_state.hpp"
#include "fem/model/force_field.hpp"
#include "fem/solve/linear_solver.hpp"

namespace myofem {

struct StepperOptions {
  int newton_iterations = 0;       ///< extra Newton iterations after the linearised step
  double newton_tolerance = 1e-9;  ///< stop once ||delta v|| <= tol * (||v|| + 1e-12 m/s)
};

/// What one step did.
struct StepReport {
  SolveReport solve;          ///< last linear solve (iterations summed over Newton iterations)
  int newton_iterations = 0;  ///< extra iterations taken
  int inverted_elements = 0;  ///< elements with det F <= 0 at the end of the step
  bool ok = true;             ///< false on solver failure, non-finite state or inversion
};

class ImplicitEulerStepper {
 public:
  /// Sizes every workspace and runs the solver's analysis. @throws std::invalid_argument on a
  /// null solver or negative Newton settings.
  ImplicitEulerStepper(const FemModel& model, std::unique_ptr<LinearSolver> solver,
                       const StepperOptions& options = {});

  /// Advances `state` by `h` seconds under node forces `external` (N, 3 x nodes; values at fixed
  /// nodes only enter the reactions) and, if given, the implicit `field` (its Jacobian enters
  /// the system matrix). Does not allocate.
  /// @pre h > 0; state and external sized for the model.
  StepReport step(double h, const Eigen::Matrix3Xd& external, FemState* state,
                  ForceField* field = nullptr);

  /// Reaction forces (N) that the supports exert on the fixed nodes after the last step,
  /// columns in FemModel::fixed_nodes() order.
  const Eigen::Matrix3Xd& reactions() const { return reactions_; }

  /// Sum of reactions() over `nodes` (each must be fixed), N.
  Eigen::Vector3d reaction_sum(const std::vector<int>& nodes) const;

  const FemModel& model() const { return model_; }
  LinearSolver& solver() { return *solver_; }
  /// Threads for the element pass and the solve (default: the caller's alone); a step gives
  /// the same bits whatever `tasks` has. @pre `tasks` outlives the stepper.
  void set_tasks(ParallelTasks& tasks) {
    assembly_.set_tasks(tasks);
    solver_->set_tasks(tasks);
  }
  /// Forgets the warm-start history and the solver's preconditioner: the next step is solved
  /// as the first step of a fresh stepper would be (bit for bit).
  void reset();

  /// What the next steps depend on besides the state: the last three steps' dv (the warm
  /// start's extrapolation) and the solver's memory. A copyable value (may allocate).
  struct Memory {
    Eigen::VectorXd dv, dv_prev, dv_prev2;
    SolverMemory solver;
  };
  Memory memory() const;
  /// Back to `memory`, so that the next steps repeat the saved stepper's bit for bit.
  /// @throws std::invalid_argument for a memory of another model's size.
  void restore(const Memory& memory);

 private:
  void gather_rhs(double h, const Eigen::Matrix3Xd& external);
  void compute_reactions(double h, const Eigen::Matrix3Xd& external, const FemState& s,
                         ForceField* field);

  const FemModel& model_;
  std::unique_ptr<LinearSolver> solver_;
  StepperOptions options_;
  ElementAssembly assembly_;
  Eigen::VectorXd rhs_, dv_, dv_prev_, dv_prev2_, guess_, correction_;  // dv_: last step's solution
  Eigen::Matrix3Xd v_start_, x_start_, w_, reactions_, field_forces_;
};

}  // namespace myofem
