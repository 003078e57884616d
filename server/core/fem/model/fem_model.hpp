#pragma once
// The immutable FEM model: mesh, per-element rest data and materials, boundary conditions, mass,
// and the sparsity pattern of the free-node system with each element's place in it. Built and
// validated once; steppers read it.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "fem/element/corotational_element.hpp"
#include "fem/element/element_rotation.hpp"
#include "fem/element/material.hpp"
#include "fem/sparse/block_sparse_matrix.hpp"
#include "mesh/tet_mesh.hpp"

namespace myofem {

/// Materials of the mesh's regions.
struct RegionMaterials {
  Material muscle{};                                                ///< region 1
  Material tendon{.youngs_modulus = 400e6, .poisson_ratio = 0.45};  ///< region 2
  const Material& of(Region r) const { return r == Region::kTendon ? tendon : muscle; }
};

enum class MassKind {
  kLumped,      ///< diagonal: each tet gives rho V / 4 to each of its nodes
  kConsistent,  ///< M_ab = rho V (1 + delta_ab) / 20 I per tet
};

/// A node that may move only within a subspace (a roller or a slider), enforced by projection:
/// its rows and columns of the system are projected and its blocked directions get identity.
struct SlidingNode {
  int node = -1;
  /// Orthogonal projector onto the directions the node may move in, e.g. I - n n^T for a
  /// roller on the plane of normal n.
  Eigen::Matrix3d allowed = Eigen::Matrix3d::Identity();
};

/// Model-wide FEM settings.
struct FemOptions {
  RotationMethod rotation = RotationMethod::kQr;
  MassKind mass = MassKind::kLumped;
  double rayleigh_mass = 0.1;                ///< alpha (1/s) in C = alpha M + beta K
  double rayleigh_stiffness = 0.1;           ///< beta (s)
  Eigen::Vector3d gravity{0.0, -9.81, 0.0};  ///< m/s^2
};

/// Pairs (a, b), a <= b, of a tet's local nodes: the 10 blocks of its symmetric stiffness.
inline constexpr std::array<std::array<int, 2>, 10> kTetBlockPairs = {
    {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

class FemModel {
 public:
  /// @param fixed_nodes nodes held by Dirichlet conditions (eliminated from the system); their
  ///   positions are whatever the state holds (rest, or moved by the caller).
  /// @throws std::invalid_argument for an invalid mesh, material, option or fixed-node index.
  /// @param sliding nodes constrained to a subspace (not fixed ones); see SlidingNode.
  /// @param couplings extra node pairs the system couples beyond the tets' edges (e.g. a
  ///   ForceField's), added to the pattern.
  FemModel(TetMesh mesh, const RegionMaterials& materials, std::vector<int> fixed_nodes,
           const FemOptions& options = {}, std::vector<SlidingNode> sliding = {},
           const std::vector<std::array<int, 2>>& couplings = {});
  /// The same with a material per tet (`tet_materials`, one per tet, each validated).
  FemModel(TetMesh mesh, const std::vector<Material>& tet_materials, std::vector<int> fixed_nodes,
           const FemOptions& options = {}, std::vector<SlidingNode> sliding = {},
           const std::vector<std::array<int, 2>>& couplings = {});

  const TetMesh& mesh() const { return mesh_; }
  const FemOptions& options() const { return options_; }
  int node_count() const { return mesh_.node_count(); }
  int element_count() const { return mesh_.tet_count(); }
  const std::vector<CorotationalElement>& elements() const { return elements_; }
  /// Element mass rho V (kg).
  const std::vector<double>& element_mass() const { return element_mass_; }
  /// Bulk modulus (Pa) of the elements whose volume is kept by nodes (the nearly incompressible
  /// model: NodalVolumeTerm), 0 for the others. full_pattern() holds that term's couplings.
  const std::vector<double>& element_bulk_modulus() const { return element_bulk_; }

  /// Fixed nodes in the order given; free index of a node, or -1 if fixed.
  const std::vector<int>& fixed_nodes() const { return fixed_nodes_; }
  int free_index(int node) const { return free_index_[node]; }
  const std::vector<int>& free_nodes() const { return free_nodes_; }
  /// Rest positions (m) of the free nodes in free-index order: one per system block row.
  Eigen::Matrix3Xd free_rest_positions() const;
  int free_dof_count() const { return 3 * static_cast<int>(free_nodes_.size()); }
  /// Position of `node` in fixed_nodes(), or -1.
  int fixed_slot(int node) const { return fixed_slot_[node]; }

  /// Pattern of the free-node system's assembled part (values zero): the tets' edges and the
  /// extra couplings.
  const BlockSparseMatrix& pattern() const { return pattern_; }
  /// pattern() widened by the nodal volume term's patch couplings (its tangent couples every
  /// pair of nodes that share a patch); pattern() itself without nearly incompressible elements.
  const BlockSparseMatrix& full_pattern() const {
    return full_pattern_ ? *full_pattern_ : pattern_;
  }
  /// For element e and pair k of kTetBlockPairs: 2 * block + transposed, or -1 when a node is
  /// fixed. "transposed" means the global block is (b, a) and receives K_ab^T.
  int block_slot(int e, int k) const { return slots_[10 * e + k]; }
  /// Slot of the block coupling nodes a and b (as block_slot: 2 * block + transposed), or -1
  /// if either is fixed. @throws std::invalid_argument if the pair is not in the pattern.
  /// For set-up only (binary search).
  int node_pair_slot(int a, int b) const;
  /// The same in full_pattern().
  int full_pair_slot(int a, int b) const;

  /// Mass matrix on the pattern: block k of M is mass_coefficient(k) * I (kg).
  const std::vector<double>& mass_coefficients() const { return mass_coeff_; }
  /// Lumped node masses (kg), also the row sums of the consistent mass.
  const Eigen::VectorXd& node_mass() const { return node_mass_; }
  /// Gravity force per node M g (N), 3 x nodes.
  const Eigen::Matrix3Xd& gravity_forces() const { return gravity_forces_; }
  /// Sliding nodes.
  const std::vector<SlidingNode>& sliding_nodes() const { return sliding_; }
  /// Projector of free node I (identity unless it slides).
  const Eigen::Matrix3d& allowed(int free_node) const { return allowed_[free_node]; }
  /// The blocks of `pattern` (pattern() or full_pattern()) whose row or column slides, in
  /// pattern order (for the projection). Set-up only.
  std::vector<int> sliding_blocks(const BlockSparseMatrix& pattern) const;

  /// Elements with at least one fixed node (reaction forces come from these alone).
  const std::vector<int>& boundary_elements() const { return boundary_elements_; }

  /// Adds -scale * M v of element e to `f` (3 x 4), for node velocities `v` (3 x 4).
  void add_element_mass_times(int e, const Eigen::Matrix<double, 3, 4>& v, double scale,
                              Eigen::Matrix<double, 3, 4>* f) const;

 private:
  TetMesh mesh_;
  FemOptions options_;
  std::vector<CorotationalElement> elements_;
  std::vector<double> element_mass_, element_bulk_;
  std::vector<int> fixed_nodes_, free_nodes_, free_index_, fixed_slot_;
  BlockSparseMatrix pattern_;
  std::optional<BlockSparseMatrix> full_pattern_;  // set when the volume term widens pattern_
  std::vector<int> slots_;
  std::vector<double> mass_coeff_;
  Eigen::VectorXd node_mass_;
  Eigen::Matrix3Xd gravity_forces_;
  std::vector<int> boundary_elements_;
  std::vector<SlidingNode> sliding_;
  std::vector<Eigen::Matrix3d> allowed_;
};

/// Sum over `nodes` (each fixed) of a per-fixed-node quantity `per_fixed` (3 x fixed nodes, in
/// fixed_nodes() order), e.g. the reaction forces of a tendon end (N).
/// @throws std::invalid_argument for a node that is not fixed.
Eigen::Vector3d sum_over_fixed(const FemModel& model, const Eigen::Matrix3Xd& per_fixed,
                               const std::vector<int>& nodes);

/// Gathers the four columns of `x` (3 x nodes) at tet `t`.
inline Eigen::Matrix<double, 3, 4> gather(const Eigen::Matrix3Xd& x, const Tet& t) {
  Eigen::Matrix<double, 3, 4> out;
  for (int k = 0; k < 4; ++k) out.col(k) = x.col(t[k]);
  return out;
}

}  // namespace myofem
