#include "fem/model/fem_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fem/model/nodal_volume_term.hpp"

namespace myofem {
namespace {

std::vector<Material> materials_of_tets(const TetMesh& mesh, const RegionMaterials& materials) {
  validate_material(materials.muscle, "material.muscle");
  validate_material(materials.tendon, "material.tendon");
  std::vector<Material> out;
  out.reserve(mesh.region.size());
  for (Region r : mesh.region) out.push_back(materials.of(r));
  return out;
}

// Slot (2 * block + transposed) of the block coupling free nodes A and B in `pattern`.
int pair_slot(const BlockSparseMatrix& pattern, int A, int B, int a, int b) {
  if (A < 0 || B < 0) return -1;
  const int blk = A <= B ? pattern.find(A, B) : pattern.find(B, A);
  if (blk < 0)
    throw std::invalid_argument("nodes " + std::to_string(a) + " and " + std::to_string(b) +
                                " are not coupled in the system pattern");
  return 2 * blk + (A > B ? 1 : 0);
}

}  // namespace

FemModel::FemModel(TetMesh mesh, const RegionMaterials& materials, std::vector<int> fixed_nodes,
                   const FemOptions& options, std::vector<SlidingNode> sliding,
                   const std::vector<std::array<int, 2>>& couplings)
    : FemModel(mesh, materials_of_tets(mesh, materials), std::move(fixed_nodes), options,
               std::move(sliding), couplings) {}

FemModel::FemModel(TetMesh mesh, const std::vector<Material>& tet_materials,
                   std::vector<int> fixed_nodes, const FemOptions& options,
                   std::vector<SlidingNode> sliding,
                   const std::vector<std::array<int, 2>>& couplings)
    : mesh_(std::move(mesh)),
      options_(options),
      fixed_nodes_(std::move(fixed_nodes)),
      sliding_(std::move(sliding)) {
  validate_mesh(mesh_, "FEM mesh");
  if (tet_materials.size() != mesh_.tets.size())
    throw std::invalid_argument(std::to_string(tet_materials.size()) + " materials for " +
                                std::to_string(mesh_.tets.size()) + " tetrahedra");
  for (size_t e = 0; e < tet_materials.size(); ++e)
    validate_material(tet_materials[e], "material of tetrahedron " + std::to_string(e));
  if (!(std::isfinite(options_.rayleigh_mass) && options_.rayleigh_mass >= 0))
    throw std::invalid_argument("fem.rayleigh_mass must be finite and >= 0 (1/s)");
  if (!(std::isfinite(options_.rayleigh_stiffness) && options_.rayleigh_stiffness >= 0))
    throw std::invalid_argument("fem.rayleigh_stiffness must be finite and >= 0 (s)");
  if (!options_.gravity.allFinite()) throw std::invalid_argument("fem.gravity must be finite");

  const int n = mesh_.node_count();
  fixed_slot_.assign(n, -1);
  for (size_t i = 0; i < fixed_nodes_.size(); ++i) {
    const int node = fixed_nodes_[i];
    if (node < 0 || node >= n)
      throw std::invalid_argument("fixed node " + std::to_string(node) + " outside [0, " +
                                  std::to_string(n - 1) + "]");
    if (fixed_slot_[node] >= 0)
      throw std::invalid_argument("fixed node " + std::to_string(node) + " listed twice");
    fixed_slot_[node] = static_cast<int>(i);
  }
  free_index_.assign(n, -1);
  for (int node = 0; node < n; ++node) {
    if (fixed_slot_[node] < 0) {
      free_index_[node] = static_cast<int>(free_nodes_.size());
      free_nodes_.push_back(node);
    }
  }
  if (free_nodes_.empty()) throw std::invalid_argument("every node is fixed: nothing to simulate");

  // Element rest data, masses.
  const int ne = mesh_.tet_count();
  elements_.reserve(ne);
  element_mass_.resize(ne);
  element_bulk_.assign(ne, 0.0);
  node_mass_ = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < ne; ++e) {
    const Tet& t = mesh_.tets[e];
    const Material& mat = tet_materials[e];
    elements_.push_back(
        CorotationalElement::make(gather(mesh_.rest, t), element_lame_parameters(mat)));
    element_bulk_[e] = mat.model == MaterialModel::kNearlyIncompressible ? bulk_modulus(mat) : 0.0;
    element_mass_[e] = mat.density * elements_.back().volume;
    for (int k = 0; k < 4; ++k) node_mass_[t[k]] += element_mass_[e] / 4.0;
  }
  gravity_forces_ = options_.gravity * node_mass_.transpose();

  // Pattern: node adjacency among free nodes, upper triangle.
  const int nf = static_cast<int>(free_nodes_.size());
  std::vector<std::vector<int>> cols(nf);
  for (int I = 0; I < nf; ++I) cols[I].push_back(I);
  for (const Tet& t : mesh_.tets) {
    for (const auto& [a, b] : kTetBlockPairs) {
      const int A = free_index_[t[a]], B = free_index_[t[b]];
      if (A < 0 || B < 0 || A == B) continue;
      cols[std::min(A, B)].push_back(std::max(A, B));
    }
  }
  const auto add_coupling = [&](int a, int b) {
    const int A = free_index_[a], B = free_index_[b];
    if (A >= 0 && B >= 0 && A != B) cols[std::min(A, B)].push_back(std::max(A, B));
  };
  for (const auto& [a, b] : couplings) {
    if (a < 0 || a >= n || b < 0 || b >= n)
      throw std::invalid_argument("coupling (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") names a node outside [0, " + std::to_string(n - 1) + "]");
    add_coupling(a, b);
  }
  const auto sort_unique = [&] {
    for (auto& c : cols) {
      std::sort(c.begin(), c.end());
      c.erase(std::unique(c.begin(), c.end()), c.end());
    }
  };
  sort_unique();
  pattern_ = BlockSparseMatrix(cols);
  const auto volume_couplings = NodalVolumeTerm::couplings(mesh_, element_bulk_);
  if (!volume_couplings.empty()) {
    for (const auto& [a, b] : volume_couplings) add_coupling(a, b);
    sort_unique();
    full_pattern_.emplace(cols);
  }

  // Element slots and mass on the pattern.
  slots_.assign(10 * ne, -1);
  mass_coeff_.assign(pattern_.block_count(), 0.0);
  for (int e = 0; e < ne; ++e) {
    const Tet& t = mesh_.tets[e];
    bool touches_fixed = false;
    for (int k = 0; k < 10; ++k) {
      const auto [a, b] = kTetBlockPairs[k];
      const int A = free_index_[t[a]], B = free_index_[t[b]];
      if (A < 0 || B < 0) {
        touches_fixed = true;
        continue;
      }
      const bool transposed = A > B;
      const int blk = transposed ? pattern_.find(B, A) : pattern_.find(A, B);
      slots_[10 * e + k] = 2 * blk + (transposed ? 1 : 0);
      const double m = element_mass_[e];
      if (options_.mass == MassKind::kLumped) {
        if (a == b) mass_coeff_[blk] += m / 4.0;
      } else {
        mass_coeff_[blk] += (a == b) ? m / 10.0 : m / 20.0;
      }
    }
    if (touches_fixed) boundary_elements_.push_back(e);
  }

  // Sliding nodes: projectors per free node.
  allowed_.assign(nf, Eigen::Matrix3d::Identity());
  for (const SlidingNode& sn : sliding_) {
    if (sn.node < 0 || sn.node >= n || free_index_[sn.node] < 0)
      throw std::invalid_argument("sliding node " + std::to_string(sn.node) +
                                  " is out of range or fixed");
    const Eigen::Matrix3d& P = sn.allowed;
    if (!P.allFinite() || !P.isApprox(P.transpose(), 1e-12) || !(P * P).isApprox(P, 1e-12))
      throw std::invalid_argument("sliding node " + std::to_string(sn.node) +
                                  ": 'allowed' must be a symmetric projector (P = P^T = P^2)");
    allowed_[free_index_[sn.node]] = P;
  }
}

std::vector<int> FemModel::sliding_blocks(const BlockSparseMatrix& pattern) const {
  std::vector<char> slides(free_nodes_.size(), 0);
  for (const SlidingNode& sn : sliding_) slides[free_index_[sn.node]] = 1;
  std::vector<int> blocks;
  const auto& rs = pattern.row_start();
  const auto& cs = pattern.columns();
  for (int I = 0; I < pattern.block_rows(); ++I)
    for (int k = rs[I]; k < rs[I + 1]; ++k)
      if (slides[I] || slides[cs[k]]) blocks.push_back(k);
  return blocks;
}

int FemModel::node_pair_slot(int a, int b) const {
  return pair_slot(pattern_, free_index_[a], free_index_[b], a, b);
}

int FemModel::full_pair_slot(int a, int b) const {
  return pair_slot(full_pattern(), free_index_[a], free_index_[b], a, b);
}

Eigen::Vector3d sum_over_fixed(const FemModel& model, const Eigen::Matrix3Xd& per_fixed,
                               const std::vector<int>& nodes) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int node : nodes) {
    const int slot = node >= 0 && node < model.node_count() ? model.fixed_slot(node) : -1;
    if (slot < 0) throw std::invalid_argument("node " + std::to_string(node) + " is not fixed");
    sum += per_fixed.col(slot);
  }
  return sum;
}

void FemModel::add_element_mass_times(int e, const Eigen::Matrix<double, 3, 4>& v, double scale,
                                      Eigen::Matrix<double, 3, 4>* f) const {
  const double m = element_mass_[e];
  if (options_.mass == MassKind::kLumped) {
    *f -= (scale * m / 4.0) * v;
  } else {
    // M_ab = m (1 + delta_ab) / 20: (M v)_a = m / 20 (v_a + sum_b v_b).
    const Eigen::Vector3d sum = v.rowwise().sum();
    *f -= (scale * m / 20.0) * (v.colwise() + sum);
  }
}

Eigen::Matrix3Xd FemModel::free_rest_positions() const {
  Eigen::Matrix3Xd x(3, static_cast<Eigen::Index>(free_nodes_.size()));
  for (size_t I = 0; I < free_nodes_.size(); ++I) x.col(I) = mesh_.rest.col(free_nodes_[I]);
  return x;
}

}  // namespace myofem
