#include "fem/assembly/element_assembly.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/LU>

namespace myofem {

ElementAssembly::ElementAssembly(const FemModel& model)
    : model_(model),
      forces_(Eigen::Matrix3Xd::Zero(3, model.node_count())),
      matrix_(model.pattern()),
      batched_(model),
      volume_(model) {
  if (expands()) {
    full_ = model.full_pattern();
    in_full_ = matrix_.blocks_in(full_);
  }
  sliding_blocks_ = model.sliding_blocks(system());
}

void ElementAssembly::keep_volume_tangent_apart() {
  if (!model_.sliding_nodes().empty())
    throw std::logic_error(
        "ElementAssembly: the volume tangent cannot be kept apart with sliding nodes");
  volume_apart_ = true;
  full_ = BlockSparseMatrix();
  in_full_.clear();
  sliding_blocks_.clear();
}

int ElementAssembly::element(int e, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v,
                             double c) {
  // The scalar path of the element force, for small subsets (the supports' elements); full
  // passes go through BatchedElementPass.
  const Tet& t = model_.mesh().tets[e];
  const CorotationalElement& el = model_.elements()[e];
  Eigen::Matrix3d ds, vs;
  for (int k = 0; k < 3; ++k) ds.col(k) = x.col(t[k + 1]) - x.col(t[0]);
  const Eigen::Matrix3d F = el.deformation_gradient(ds);
  const Eigen::Matrix3d R = el.rotation(ds, F, model_.options().rotation);
  // Effective gradient F + c L carries the -c K(R) v term through the same linear law.
  Eigen::Matrix3d F_eff = F;
  if (v != nullptr && c != 0.0) {
    for (int k = 0; k < 3; ++k) vs.col(k) = v->col(t[k + 1]) - v->col(t[0]);
    F_eff.noalias() += c * vs * el.dm_inv;
  }
  const Eigen::Matrix<double, 3, 4> f = el.forces(F_eff, R);
  for (int k = 0; k < 4; ++k) forces_.col(t[k]) += f.col(k);
  return F.determinant() <= 0.0 ? 1 : 0;
}

int ElementAssembly::run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, const Pass& pass) {
  const double c = pass.damping, force_scale = pass.force, mass_scale = pass.mass,
               stiffness_scale = pass.stiffness;
  const bool assemble = pass.assemble, geometric = pass.geometric;
  forces_.setZero();
  if (assemble) {
    // Start from the (constant) mass part: block k is mass_scale * m_k * I.
    auto& vals = matrix_.values();
    const auto& mc = model_.mass_coefficients();
    std::fill(vals.begin(), vals.end(), 0.0);
    for (size_t k = 0; k < mc.size(); ++k) {
      const double m = mass_scale * mc[k];
      vals[9 * k] = vals[9 * k + 4] = vals[9 * k + 8] = m;
    }
  }
  const int inverted = batched_.run(x, v, c, force_scale, stiffness_scale, geometric, &forces_,
                                    assemble ? matrix_.values().data() : nullptr, *tasks_);
  volume_.add_forces(x, v, c, force_scale, &forces_);
  if (assemble && !volume_.empty()) {
    volume_.update_tangent(stiffness_scale);
    if (expands()) {
      std::fill(full_.values().begin(), full_.values().end(), 0.0);
      if (geometric) volume_.add_pressure_stiffness(x, stiffness_scale, full_.values().data());
    }
  }
  return inverted;
}

int ElementAssembly::run_subset(const std::vector<int>& elements, const Eigen::Matrix3Xd& x,
                                const Eigen::Matrix3Xd* v, double c) {
  forces_.setZero();
  int inverted = 0;
  for (int e : elements) inverted += element(e, x, v, c);
  volume_.add_forces(x, v, c, 1.0, &forces_);
  return inverted;
}

const BlockSparseMatrix& ElementAssembly::finish_system(double* rhs) {
  if (expands()) {
    matrix_.add_into(in_full_, &full_);
    volume_.add_blocks(full_.values().data());
  }
  BlockSparseMatrix& A = expands() ? full_ : matrix_;
  project_sliding(&A, rhs);
  return A;
}

void ElementAssembly::project_sliding(BlockSparseMatrix* A, double* rhs) const {
  if (model_.sliding_nodes().empty()) return;
  const auto& rs = A->row_start();
  const auto& cs = A->columns();
  int I = 0;
  for (int k : sliding_blocks_) {
    while (k >= rs[I + 1]) ++I;
    const int J = cs[k];
    auto b = A->block(k);
    b = (model_.allowed(I) * b * model_.allowed(J)).eval();
    if (I == J) b += Eigen::Matrix3d::Identity() - model_.allowed(I);
  }
  for (const SlidingNode& sn : model_.sliding_nodes()) {
    const int f = model_.free_index(sn.node);
    Eigen::Map<Eigen::Vector3d> r(rhs + 3 * f);
    r = (sn.allowed * r).eval();
  }
}

double ElementAssembly::elastic_energy(const Eigen::Matrix3Xd& x) const {
  double w = 0;
  for (int e = 0; e < model_.element_count(); ++e) {
    const Tet& t = model_.mesh().tets[e];
    const CorotationalElement& el = model_.elements()[e];
    Eigen::Matrix3d ds;
    for (int k = 0; k < 3; ++k) ds.col(k) = x.col(t[k + 1]) - x.col(t[0]);
    const Eigen::Matrix3d F = el.deformation_gradient(ds);
    const Eigen::Matrix3d R = el.rotation(ds, F, model_.options().rotation);
    const Eigen::Matrix3d H = R.transpose() * F - Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d eps = 0.5 * (H + H.transpose());
    w += el.volume * (el.mu * eps.squaredNorm() + 0.5 * el.lambda * eps.trace() * eps.trace());
  }
  return w + volume_.energy(x);
}

int ElementAssembly::count_inverted(const Eigen::Matrix3Xd& x) const {
  int inverted = 0;
  for (const Tet& t : model_.mesh().tets) inverted += signed_volume(x, t) <= 0.0 ? 1 : 0;
  return inverted;
}

void ElementAssembly::subtract_mass_times(const Eigen::Matrix3Xd& w, double scale) {
  if (model_.options().mass == MassKind::kLumped) {
    forces_ -= scale * (w.array().rowwise() * model_.node_mass().transpose().array()).matrix();
    return;
  }
  for (int e = 0; e < model_.element_count(); ++e) {
    const Tet& t = model_.mesh().tets[e];
    Eigen::Matrix<double, 3, 4> f = Eigen::Matrix<double, 3, 4>::Zero();
    model_.add_element_mass_times(e, gather(w, t), scale, &f);
    for (int k = 0; k < 4; ++k) forces_.col(t[k]) += f.col(k);
  }
}

}  // namespace myofem
