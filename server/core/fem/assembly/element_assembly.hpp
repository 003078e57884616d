#pragma once
// One pass over the elements: corotational forces, optionally the system matrix
//   A = mass_scale M + stiffness_scale K(R)
// on the free-node pattern, and with them the nodal volume term of the nearly incompressible
// regions (NodalVolumeTerm: its force and tangent). The volume tangent is added on the wider
// full pattern (system()), or kept apart for a solver that applies it matrix-free. Shared by
// the implicit stepper and the static solver. Buffers are sized at construction; a pass never
// allocates.

#include <Eigen/Core>

#include "fem/assembly/batched_element_pass.hpp"
#include "fem/model/fem_model.hpp"
#include "fem/model/nodal_volume_term.hpp"
#include "fem/sparse/block_sparse_matrix.hpp"

namespace myofem {

class ElementAssembly {
 public:
  explicit ElementAssembly(const FemModel& model);

  /// Threads for the element pass (default: the caller's alone). The result is the same bits
  /// whatever `tasks` has. @pre `tasks` outlives this assembly.
  void set_tasks(ParallelTasks& tasks) {
    tasks_ = &tasks;
    volume_.set_tasks(tasks);
  }

  /// The scales of one pass, named: a swapped pair would compile and silently change the
  /// linearisation.
  struct Pass {
    double damping = 0;      ///< c (s): the force includes -c K(R) v (0 without v)
    double force = 1;        ///< force_scale: the forces' factor (unitless, or h for impulses)
    bool assemble = false;   ///< also set the matrix
    double mass = 0;         ///< mass_scale: the matrix's M factor
    double stiffness = 0;    ///< stiffness_scale: the matrix's K(R) factor
    bool geometric = false;  ///< add the initial-stress stiffness (below)
  };

  /// Sets forces() = force * sum_e f_e(F(x) + c L(v), R(x)), i.e. the elastic force plus
  /// -c K(R) v (pass v = nullptr for c = 0), over all nodes including fixed ones. With
  /// `pass.assemble` also sets matrix() = mass M + stiffness K(R).
  /// @return the number of elements with det F <= 0 (inverted or flat) at x.
  /// With `geometric` the matrix also gets the initial-stress (geometric) stiffness
  /// K_sigma,ab = V (g_a^T sigma g_b) I of each element's current stress: the tension
  /// stiffening (a taut tendon's lateral stiffness T/L) that K(R) alone leaves out, and the
  /// volume term's pressure stiffness (not with the tangent kept apart).
  /// The volume term's tangent (stiffness_scale times its own) joins the system in
  /// finish_system(); matrix() holds the rest.
  int run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, const Pass& pass);

  /// Same force over `elements` only (no matrix), into forces(), which is zeroed first, plus
  /// the whole nodal volume term (its force at a node depends on the patches around it; cheap
  /// beside the element pass). What it gives at the nodes of `elements` is their full force.
  int run_subset(const std::vector<int>& elements, const Eigen::Matrix3Xd& x,
                 const Eigen::Matrix3Xd* v, double c);

  /// The volume term's tangent stays out of system() from now on: a solver that takes a
  /// MatrixFreeTerm applies volume_term() instead (set-up; frees the full-pattern matrix).
  /// @throws std::logic_error with sliding nodes, whose projection the term does not apply.
  void keep_volume_tangent_apart();
  bool volume_tangent_apart() const { return volume_apart_; }

  /// Completes the system of the last run() once every other contribution is in matrix() (a
  /// force field's): adds the volume tangent on the full pattern unless it is kept apart, then
  /// applies the sliding-node projection to it and to `rhs` (free dofs):
  /// A_IJ <- P_I A_IJ P_J, A_II += I - P_I, b_I <- P_I b_I. Solutions then satisfy P x = x.
  /// @return system(). Does not allocate.
  const BlockSparseMatrix& finish_system(double* rhs);
  /// The system matrix: matrix() itself without a volume term or with its tangent kept apart,
  /// else its full-pattern sum with the tangent (valid after finish_system()).
  const BlockSparseMatrix& system() const { return expands() ? full_ : matrix_; }

  /// Elastic energy (J) at positions x: the corotational law's
  /// sum_e V (mu eps:eps + lambda/2 tr(eps)^2), eps = sym(R^T F - I), plus the nodal volume
  /// term's (NodalVolumeTerm::energy).
  double elastic_energy(const Eigen::Matrix3Xd& x) const;

  /// Number of elements with det F <= 0 at positions x.
  int count_inverted(const Eigen::Matrix3Xd& x) const;

  /// Subtracts scale * M w from forces() (all nodes).
  void subtract_mass_times(const Eigen::Matrix3Xd& w, double scale);

  Eigen::Matrix3Xd& forces() { return forces_; }
  /// The assembled part of the system, on FemModel::pattern().
  const BlockSparseMatrix& matrix() const { return matrix_; }
  BlockSparseMatrix& matrix() { return matrix_; }
  /// The nodal volume term (empty without nearly incompressible regions), as of the last pass.
  const NodalVolumeTerm& volume_term() const { return volume_; }

 private:
  int element(int e, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c);
  bool expands() const { return !volume_.empty() && !volume_apart_; }
  void project_sliding(BlockSparseMatrix* A, double* rhs) const;

  const FemModel& model_;
  Eigen::Matrix3Xd forces_;
  BlockSparseMatrix matrix_;
  BatchedElementPass batched_;
  NodalVolumeTerm volume_;
  bool volume_apart_ = false;
  BlockSparseMatrix full_;           // matrix_ plus the volume tangent, when it expands
  std::vector<int> in_full_;         // matrix_'s blocks in full_
  std::vector<int> sliding_blocks_;  // system()'s blocks that a sliding node's row or column has
  ParallelTasks* tasks_ = &inline_tasks();
};

}  // namespace myofem
