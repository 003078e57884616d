#pragma once
// The volumetric energy of the nearly incompressible material, on nodal volumes (average nodal
// pressure tetrahedra, Bonet & Burton 1998):
//   U = sum_n kappa_n / 2 V0_n (v_n / V0_n - 1)^2,   v_n = sum_{e ∋ n} V_e / 4,
// V_e the current volume of tet e and V0_n, kappa_n the rest nodal volume and its volume-averaged
// bulk modulus. One pressure per node, p_n = kappa_n (v_n / V0_n - 1), instead of one per tet:
// a mesh of linear tets has about five times fewer nodes than tets, so it keeps its volume node
// by node without the per-tet constraint count that locks it. The force on node a is
//   f_a = -sum_e pbar_e dV_e/dx_a,   pbar_e the mean pressure of e's four nodes,
// and the tangent K = sum_n kappa_n / V0_n b_n b_n^T (+ sum_e pbar_e d2V_e/dx2), b_n = dv_n/dx,
// couples each node's whole patch: FemModel::full_pattern() holds every pair of nodes that share
// a node's patch (couplings()). That tangent is several times wider than the tets' own pattern,
// so the implicit step applies it matrix-free (MatrixFreeTerm) and assembles its blocks only for
// the preconditioner's factor. Rigid motions leave every V_e, so the force, unchanged; a uniform
// deformation gives one pressure everywhere, so interior forces cancel (the patch test).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "fem/model/fem_model.hpp"
#include "fem/model/matrix_free_term.hpp"
#include "fem/parallel/parallel_tasks.hpp"

namespace myofem {

class NodalVolumeTerm final : public MatrixFreeTerm {
 public:
  /// The term over the model's elements with a bulk modulus (FemModel::element_bulk_modulus()
  /// > 0); empty when there are none. Sizes every workspace.
  explicit NodalVolumeTerm(const FemModel& model);

  bool empty() const { return nodes_.empty(); }

  /// Threads for the passes (default: the caller's alone); the same bits whatever `tasks` has.
  /// @pre `tasks` outlives this term.
  void set_tasks(ParallelTasks& tasks) { tasks_ = &tasks; }

  /// Node pairs (a, b), a < b, that share the patch of some node, for the elements with
  /// `element_bulk` > 0 (Pa): the couplings its tangent adds to the element pattern.
  static std::vector<std::array<int, 2>> couplings(const TetMesh& mesh,
                                                   const std::vector<double>& element_bulk);

  /// At positions x (m) evaluates the volumes and pressures and adds
  ///   force_scale (f(x) - c K v)   (N)
  /// into `forces` (3 x nodes), the -c K v term (Rayleigh stiffness damping and the implicit
  /// step's -h K v) for velocities v (skipped when v is null). Does not allocate.
  void add_forces(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c,
                  double force_scale, Eigen::Matrix3Xd* forces);

  /// Makes the term's tangent T = scale * sum_n kappa_n / V0_n b_n b_n^T at the last
  /// add_forces()'s positions (b_n = dv_n/dx from its volume gradients): what multiply_add()
  /// and add_blocks() apply. Does not allocate.
  void update_tangent(double scale);

  /// y += T x on the free dofs, patch by patch: y_a += w_n b_na (sum_b b_nb . x_b). Does not
  /// allocate. @pre update_tangent() was called.
  void multiply_add(const double* x, double* y) const override;
  /// Adds T's blocks w_n b_na b_nb^T into full-pattern `values`. Does not allocate.
  /// @pre update_tangent() was called.
  void add_blocks(double* values) const override;

  /// Adds the pressure term scale * sum_e pbar_e d2V_e/dx2 (indefinite, as the corotational
  /// initial-stress stiffness; for the static solver's tangent) into full-pattern `values`. It
  /// uses the last add_forces()'s pressures, its -c K v part included (the static solver passes
  /// c = 0). Does not allocate. @pre x are the positions of the last add_forces().
  void add_pressure_stiffness(const Eigen::Matrix3Xd& x, double scale, double* values) const;

  /// U (J) at positions x. Allocates its nodal volumes: for the static solver and tests, not
  /// for the step.
  double energy(const Eigen::Matrix3Xd& x) const;

  /// v_n / V0_n of each node of the term at the last add_forces(), and those nodes.
  const std::vector<double>& volume_ratios() const { return ratio_; }
  const std::vector<int>& nodes() const { return nodes_; }

 private:
  // Current volume of local element i and its gradient dV/dx (3 x 4, m^2).
  double element_volume(const Eigen::Matrix3Xd& x, int i, Eigen::Matrix<double, 3, 4>* grad) const;
  // Volumes and rates (v: null for none) of the local elements `part` into ratio_ and rate_.
  void sum_volumes(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v,
                   const std::vector<int>& part);
  void scatter_forces(double force_scale, const std::vector<int>& part, Eigen::Matrix3Xd* forces);
  void update_patch_gradients(double scale, const std::vector<int>& part);
  void multiply_add_patches(const std::vector<int>& part, const double* x, double* y) const;
  void add_patch_blocks(const std::vector<int>& part, double* values) const;

  const FemModel& model_;
  std::vector<int> elements_;               // model elements in the term
  std::vector<int> nodes_;                  // model nodes of those elements
  std::vector<int> local_;                  // model node -> index into nodes_, or -1
  std::vector<double> rest_volume_, bulk_;  // V0_n (m^3), kappa_n (Pa)
  // Node patches: for local node n, entries [patch_start_[n], patch_start_[n + 1]) of
  // patch_elements_ (local elements) with, 4 per entry, the index in the patch's sorted nodes of
  // each of the element's nodes; the patch's node count patch_nodes_[n]; its nodes' first
  // column patch_column_[n] in patch_gradient_, whose columns' free dofs (3 * free index, or -1
  // for a fixed node) are patch_dof_; and the full-pattern slots of its node pairs (i <= j, row
  // by row) from pair_start_[n] in pair_slots_.
  std::vector<int> patch_start_, patch_elements_, patch_index_, patch_nodes_;
  std::vector<int> patch_column_, patch_dof_;
  std::vector<int> pair_start_, pair_slots_;
  std::vector<int> edge_slots_;  // full-pattern slots of each local element's six edges
  // Workspaces.
  std::vector<Eigen::Matrix<double, 3, 4>> grad_;  // dV_e/dx per local element (m^2)
  std::vector<double> mean_pressure_;              // pbar_e + c qbar_e per local element (Pa)
  std::vector<double> ratio_, rate_, pressure_;    // per local node: v/V0, dv/dt, p (+ c q)
  Eigen::Matrix3Xd patch_gradient_;  // b_n (m^2) of every patch, patch_column_[n] onwards
  std::vector<double> weight_;       // w_n = scale kappa_n / V0_n (Pa/m^3)
  // The element partition's halves and separator: local elements, and local nodes by where
  // their patch lies (a half, or across the separator).
  std::array<std::vector<int>, 3> element_parts_, node_parts_;
  ParallelTasks* tasks_ = &inline_tasks();
};

}  // namespace myofem
