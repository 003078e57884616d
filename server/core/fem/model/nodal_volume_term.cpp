#include "fem/model/nodal_volume_term.hpp"

#include <algorithm>

#include <Eigen/Geometry>

#include "fem/element/cross_product_matrix.hpp"
#include "fem/parallel/element_partition.hpp"

namespace myofem {
namespace {

// Each tet gives a quarter of its volume to each of its nodes.
constexpr double kNodeShare = 0.25;
// Index of the element partition's separator among the parts (0, 1: its halves).
constexpr int kSeparator = 2;
// kTetBlockPairs from here on are a tet's six edges (node pairs a < b).
constexpr int kFirstEdgePair = 4;
constexpr int kEdgePairs = 6;

// The model elements with a bulk modulus, each node's elements among them (CSR), and the
// sorted, unique nodes of each node's patch.
struct Patches {
  std::vector<int> elements;
  std::vector<int> start, members;    // node -> positions into `elements`
  std::vector<int> ring_start, ring;  // node -> the patch's nodes
};

Patches make_patches(const TetMesh& mesh, const std::vector<double>& element_bulk) {
  Patches p;
  const int n = mesh.node_count();
  for (int e = 0; e < mesh.tet_count(); ++e)
    if (element_bulk[e] > 0) p.elements.push_back(e);
  p.start.assign(n + 1, 0);
  for (int e : p.elements)
    for (int node : mesh.tets[e]) ++p.start[node + 1];
  for (int i = 0; i < n; ++i) p.start[i + 1] += p.start[i];
  p.members.resize(p.start[n]);
  std::vector<int> fill(p.start.begin(), p.start.end() - 1);
  for (int i = 0; i < static_cast<int>(p.elements.size()); ++i)
    for (int node : mesh.tets[p.elements[i]]) p.members[fill[node]++] = i;
  p.ring_start.assign(1, 0);
  std::vector<int> ring;
  for (int node = 0; node < n; ++node) {
    ring.clear();
    for (int k = p.start[node]; k < p.start[node + 1]; ++k)
      for (int m : mesh.tets[p.elements[p.members[k]]]) ring.push_back(m);
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    p.ring.insert(p.ring.end(), ring.begin(), ring.end());
    p.ring_start.push_back(static_cast<int>(p.ring.size()));
  }
  return p;
}

// The pattern block of `slot` (FemModel::block_slot's coding: 2 * block + transposed, a
// transposed slot's block being (b, a), which takes the transpose of what (a, b) gets).
Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> slot_block(int slot, double* values) {
  return Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values + 9 * (slot >> 1));
}
bool transposed(int slot) { return (slot & 1) != 0; }

}  // namespace

std::vector<std::array<int, 2>> NodalVolumeTerm::couplings(
    const TetMesh& mesh, const std::vector<double>& element_bulk) {
  const Patches p = make_patches(mesh, element_bulk);
  std::vector<std::array<int, 2>> out;
  for (int node = 0; node < mesh.node_count(); ++node)
    for (int i = p.ring_start[node]; i < p.ring_start[node + 1]; ++i)
      for (int j = i + 1; j < p.ring_start[node + 1]; ++j) out.push_back({p.ring[i], p.ring[j]});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

NodalVolumeTerm::NodalVolumeTerm(const FemModel& model) : model_(model) {
  const TetMesh& mesh = model.mesh();
  const std::vector<double>& bulk = model.element_bulk_modulus();
  Patches p = make_patches(mesh, bulk);
  elements_ = std::move(p.elements);
  local_.assign(mesh.node_count(), -1);
  patch_start_.push_back(0);
  pair_start_.push_back(0);
  for (int node = 0; node < mesh.node_count(); ++node) {
    if (p.start[node] == p.start[node + 1]) continue;
    local_[node] = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
    const int* ring = p.ring.data() + p.ring_start[node];
    const int m = p.ring_start[node + 1] - p.ring_start[node];
    double v0 = 0, kv0 = 0;
    for (int k = p.start[node]; k < p.start[node + 1]; ++k) {
      const int i = p.members[k], e = elements_[i];
      const double share = kNodeShare * model.elements()[e].volume;
      v0 += share;
      kv0 += bulk[e] * share;
      patch_elements_.push_back(i);
      for (int a : mesh.tets[e])
        patch_index_.push_back(static_cast<int>(std::lower_bound(ring, ring + m, a) - ring));
    }
    rest_volume_.push_back(v0);
    bulk_.push_back(kv0 / v0);
    patch_start_.push_back(static_cast<int>(patch_elements_.size()));
    patch_nodes_.push_back(m);
    patch_column_.push_back(static_cast<int>(patch_dof_.size()));
    for (int i = 0; i < m; ++i) {
      const int free = model.free_index(ring[i]);
      patch_dof_.push_back(free < 0 ? -1 : 3 * free);
    }
    for (int i = 0; i < m; ++i)
      for (int j = i; j < m; ++j) pair_slots_.push_back(model.full_pair_slot(ring[i], ring[j]));
    pair_start_.push_back(static_cast<int>(pair_slots_.size()));
  }
  // The two-thread split: the element partition's halves share no node, so neither do their
  // volume sums and force scatters; a node whose elements all lie in one half has a patch of
  // that half's nodes alone, so the two halves' patch tangents write disjoint blocks.
  const ElementPartition partition = partition_elements(mesh);
  std::vector<int> part_of(mesh.tet_count(), kSeparator);
  for (int h = 0; h < 2; ++h)
    for (int e : partition.halves[h]) part_of[e] = h;
  for (int i = 0; i < static_cast<int>(elements_.size()); ++i)
    element_parts_[part_of[elements_[i]]].push_back(i);
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    int part = part_of[elements_[patch_elements_[patch_start_[n]]]];
    for (int k = patch_start_[n]; k < patch_start_[n + 1]; ++k)
      if (part_of[elements_[patch_elements_[k]]] != part) part = kSeparator;
    node_parts_[part].push_back(n);
  }
  for (int e : elements_)
    for (int k = kFirstEdgePair; k < 10; ++k) {
      const auto [a, b] = kTetBlockPairs[k];
      edge_slots_.push_back(model.full_pair_slot(mesh.tets[e][a], mesh.tets[e][b]));
    }
  grad_.resize(elements_.size());
  mean_pressure_.assign(elements_.size(), 0.0);
  ratio_.assign(nodes_.size(), 1.0);
  rate_.assign(nodes_.size(), 0.0);
  pressure_.assign(nodes_.size(), 0.0);
  patch_gradient_.setZero(3, static_cast<int>(patch_dof_.size()));
  weight_.assign(nodes_.size(), 0.0);
}

double NodalVolumeTerm::element_volume(const Eigen::Matrix3Xd& x, int i,
                                       Eigen::Matrix<double, 3, 4>* grad) const {
  const Tet& t = model_.mesh().tets[elements_[i]];
  const Eigen::Vector3d d1 = x.col(t[1]) - x.col(t[0]), d2 = x.col(t[2]) - x.col(t[0]),
                        d3 = x.col(t[3]) - x.col(t[0]);
  constexpr double kSixth = 1.0 / 6.0;  // V = d1 . (d2 x d3) / 6
  grad->col(1) = kSixth * d2.cross(d3);
  grad->col(2) = kSixth * d3.cross(d1);
  grad->col(3) = kSixth * d1.cross(d2);
  grad->col(0) = -(grad->col(1) + grad->col(2) + grad->col(3));
  return d1.dot(grad->col(1));
}

void NodalVolumeTerm::sum_volumes(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v,
                                  const std::vector<int>& part) {
  const TetMesh& mesh = model_.mesh();
  for (int i : part) {
    const Tet& t = mesh.tets[elements_[i]];
    const double vol = element_volume(x, i, &grad_[i]);
    double dvol = 0;
    if (v != nullptr)
      for (int k = 0; k < 4; ++k) dvol += grad_[i].col(k).dot(v->col(t[k]));
    for (int node : t) {
      ratio_[local_[node]] += kNodeShare * vol;
      rate_[local_[node]] += kNodeShare * dvol;
    }
  }
}

void NodalVolumeTerm::scatter_forces(double force_scale, const std::vector<int>& part,
                                     Eigen::Matrix3Xd* forces) {
  const TetMesh& mesh = model_.mesh();
  for (int i : part) {
    const Tet& t = mesh.tets[elements_[i]];
    double mean = 0;
    for (int node : t) mean += kNodeShare * pressure_[local_[node]];
    mean_pressure_[i] = mean;
    for (int k = 0; k < 4; ++k) forces->col(t[k]) -= (force_scale * mean) * grad_[i].col(k);
  }
}

void NodalVolumeTerm::add_forces(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c,
                                 double force_scale, Eigen::Matrix3Xd* forces) {
  if (empty()) return;
  std::fill(ratio_.begin(), ratio_.end(), 0.0);
  std::fill(rate_.begin(), rate_.end(), 0.0);
  const Eigen::Matrix3Xd* rates = v != nullptr && c != 0.0 ? v : nullptr;
  tasks_->run(2, [&](int h) { sum_volumes(x, rates, element_parts_[h]); });
  sum_volumes(x, rates, element_parts_[kSeparator]);
  for (size_t n = 0; n < nodes_.size(); ++n) {
    ratio_[n] /= rest_volume_[n];
    // p = kappa (v / V0 - 1), and c times its rate, kappa / V0 dv/dt, for the -c K v term.
    pressure_[n] = bulk_[n] * (ratio_[n] - 1.0 + c * rate_[n] / rest_volume_[n]);
  }
  tasks_->run(2, [&](int h) { scatter_forces(force_scale, element_parts_[h], forces); });
  scatter_forces(force_scale, element_parts_[kSeparator], forces);
}

void NodalVolumeTerm::update_tangent(double scale) {
  if (empty()) return;
  tasks_->run(2, [&](int h) { update_patch_gradients(scale, node_parts_[h]); });
  update_patch_gradients(scale, node_parts_[kSeparator]);
}

void NodalVolumeTerm::update_patch_gradients(double scale, const std::vector<int>& part) {
  for (int n : part) {
    auto b = patch_gradient_.middleCols(patch_column_[n], patch_nodes_[n]);
    b.setZero();
    for (int k = patch_start_[n]; k < patch_start_[n + 1]; ++k) {
      const Eigen::Matrix<double, 3, 4>& g = grad_[patch_elements_[k]];
      for (int a = 0; a < 4; ++a) b.col(patch_index_[4 * k + a]) += kNodeShare * g.col(a);
    }
    weight_[n] = scale * bulk_[n] / rest_volume_[n];
  }
}

void NodalVolumeTerm::multiply_add(const double* x, double* y) const {
  if (empty()) return;
  // On the calling thread alone, part after part (the halves', then the separator's), in one
  // order: the result does not depend on how the rest of the step was split.
  for (const std::vector<int>& part : node_parts_) multiply_add_patches(part, x, y);
}

void NodalVolumeTerm::multiply_add_patches(const std::vector<int>& part, const double* x,
                                           double* y) const {
  for (int n : part) {
    const int first = patch_column_[n], m = patch_nodes_[n];
    const int* dof = patch_dof_.data() + first;
    double dv = 0;  // b_n . x: the patch volume's rate along x
    for (int i = 0; i < m; ++i)
      if (dof[i] >= 0)
        dv += patch_gradient_.col(first + i).dot(Eigen::Map<const Eigen::Vector3d>(x + dof[i]));
    const double wdv = weight_[n] * dv;
    for (int i = 0; i < m; ++i)
      if (dof[i] >= 0)
        Eigen::Map<Eigen::Vector3d>(y + dof[i]) += wdv * patch_gradient_.col(first + i);
  }
}

void NodalVolumeTerm::add_blocks(double* values) const {
  if (empty()) return;
  // A node whose patch lies in one half writes only that half's blocks (see the constructor).
  tasks_->run(2, [&](int h) { add_patch_blocks(node_parts_[h], values); });
  add_patch_blocks(node_parts_[kSeparator], values);
}

void NodalVolumeTerm::add_patch_blocks(const std::vector<int>& part, double* values) const {
  for (int n : part) {
    const int m = patch_nodes_[n];
    const auto b = patch_gradient_.middleCols(patch_column_[n], m);
    const double w = weight_[n];
    const int* slot = pair_slots_.data() + pair_start_[n];
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector3d wb = w * b.col(i);
      for (int j = i; j < m; ++j, ++slot) {
        if (*slot < 0) continue;
        // Block (i, j) is w b_i b_j^T; a transposed slot takes b_j (w b_i)^T.
        if (transposed(*slot)) {
          slot_block(*slot, values).noalias() += b.col(j) * wb.transpose();
        } else {
          slot_block(*slot, values).noalias() += wb * b.col(j).transpose();
        }
      }
    }
  }
}

void NodalVolumeTerm::add_pressure_stiffness(const Eigen::Matrix3Xd& x, double scale,
                                             double* values) const {
  if (empty()) return;
  const TetMesh& mesh = model_.mesh();
  for (size_t i = 0; i < elements_.size(); ++i) {
    const int e = elements_[i];
    const Tet& t = mesh.tets[e];
    const double s = scale * mean_pressure_[i];
    if (s == 0.0) continue;
    // H[a][b] = d2V/dx_a dx_b (m). With edges d_k = x_k - x_0 and dV/dx_1 = d2 x d3 / 6 (and
    // cyclically), d2V/dx_a dx_b = -[d_c]x / 6 for (a, b, c) a cyclic order of (1, 2, 3); the
    // rows and columns of node 0 follow from sum_a dV/dx_a = 0.
    Eigen::Matrix3d H[4][4];
    const Eigen::Vector3d d1 = x.col(t[1]) - x.col(t[0]), d2 = x.col(t[2]) - x.col(t[0]),
                          d3 = x.col(t[3]) - x.col(t[0]);
    constexpr double kSixth = 1.0 / 6.0;
    H[1][2] = -kSixth * cross_product_matrix(d3);
    H[1][3] = kSixth * cross_product_matrix(d2);
    H[2][3] = -kSixth * cross_product_matrix(d1);
    H[2][1] = -H[1][2];
    H[3][1] = -H[1][3];
    H[3][2] = -H[2][3];
    for (int a = 1; a < 4; ++a) {
      H[a][a].setZero();
      H[a][0] = -(H[a][1] + H[a][2] + H[a][3]);
      H[0][a] = -H[a][0];  // the Hessian is symmetric and each off-diagonal block skew
    }
    for (int k = kFirstEdgePair; k < 10; ++k) {  // the diagonal blocks are zero
      const int slot = edge_slots_[kEdgePairs * i + k - kFirstEdgePair];
      if (slot < 0) continue;
      const auto [a, b] = kTetBlockPairs[k];
      if (transposed(slot)) {
        slot_block(slot, values) += s * H[a][b].transpose();
      } else {
        slot_block(slot, values) += s * H[a][b];
      }
    }
  }
}

double NodalVolumeTerm::energy(const Eigen::Matrix3Xd& x) const {
  std::vector<double> volume(nodes_.size(), 0.0);
  Eigen::Matrix<double, 3, 4> grad;
  for (size_t i = 0; i < elements_.size(); ++i) {
    const double vol = element_volume(x, static_cast<int>(i), &grad);
    for (int node : model_.mesh().tets[elements_[i]]) volume[local_[node]] += kNodeShare * vol;
  }
  double u = 0;
  for (size_t n = 0; n < nodes_.size(); ++n) {
    const double strain = volume[n] / rest_volume_[n] - 1.0;
    u += 0.5 * bulk_[n] * rest_volume_[n] * strain * strain;
  }
  return u;
}

}  // namespace myofem
