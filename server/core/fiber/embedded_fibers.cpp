#include "fiber/embedded_fibers.hpp"

#include "mesh/tet_locator.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace myofem {
namespace {

// Barycentric coordinates of X in tet t at rest positions `rest`.
Eigen::Vector4d barycentric(const TetMesh& mesh, const Tet& t, const Eigen::Vector3d& X) {
  Eigen::Matrix3d D;
  for (int k = 0; k < 3; ++k) D.col(k) = mesh.rest.col(t[k + 1]) - mesh.rest.col(t[0]);
  const Eigen::Vector3d w = D.inverse() * (X - mesh.rest.col(t[0]));
  return {1 - w.sum(), w[0], w[1], w[2]};
}

}  // namespace

EmbeddedFibers::EmbeddedFibers(const TetMesh& mesh,
                               const std::vector<std::vector<Eigen::Vector3d>>& fibers,
                               const HillParams& hill, double ratio,
                               const std::vector<double>& force_share)
    : hill_(hill) {
  validate_hill(hill_);
  if (fibers.empty()) throw std::invalid_argument("fibers: at least one fiber is required");
  if (!force_share.empty() && force_share.size() != fibers.size())
    throw std::invalid_argument("fibers: " + std::to_string(force_share.size()) +
                                " force shares for " + std::to_string(fibers.size()) + " fibers");
  fiber_count_ = static_cast<int>(fibers.size());
  elements_per_fiber_ = 0;
  const TetLocator locator(mesh);
  for (size_t f = 0; f < fibers.size(); ++f) {
    if (fibers[f].size() < 2)
      throw std::invalid_argument("fiber " + std::to_string(f) + " has " +
                                  std::to_string(fibers[f].size()) + " points (at least 2)");
    const int first = static_cast<int>(points_.size());
    for (size_t i = 0; i < fibers[f].size(); ++i) {
      const Eigen::Vector3d& X = fibers[f][i];
      // The containing tet: the one whose smallest barycentric coordinate is largest, first
      // in index order among equals. Only tets whose bounding boxes reach X's bucket can hold
      // it (the locator lists them in index order): the same choice as a search of all tets.
      double best = -std::numeric_limits<double>::infinity();
      int best_tet = -1;
      Eigen::Vector4d best_w;
      for (int e : locator.candidates(X)) {
        const Eigen::Vector4d w = barycentric(mesh, mesh.tets[e], X);
        if (w.minCoeff() > best) {
          best = w.minCoeff();
          best_tet = e;
          best_w = w;
        }
      }
      if (best < -1e-9)
        throw std::invalid_argument("fiber " + std::to_string(f) + " point " + std::to_string(i) +
                                    " lies outside the mesh");
      Point p;
      for (int k = 0; k < 4; ++k) {
        if (std::abs(best_w[k]) < 1e-12) continue;  // on a face, edge or node: fewer nodes
        p.node[p.count] = mesh.tets[best_tet][k];
        p.weight[p.count] = best_w[k];
        ++p.count;
      }
      points_.push_back(p);
    }
    for (size_t i = 0; i + 1 < fibers[f].size(); ++i) {
      const double l0 = (fibers[f][i + 1] - fibers[f][i]).norm();
      if (!(l0 > 0))
        throw std::invalid_argument("fiber " + std::to_string(f) + " segment " + std::to_string(i) +
                                    " has zero length");
      elements_.push_back({first + static_cast<int>(i), first + static_cast<int>(i) + 1, l0, l0});
      if (!force_share.empty())
        element_force_.push_back(hill_.max_isometric_force * force_share[f]);
      last_of_fiber_.push_back(i + 2 == fibers[f].size());
    }
    elements_per_fiber_ =
        std::max<int>(elements_per_fiber_, static_cast<int>(fibers[f].size()) - 1);
  }
  element_strain_.assign(elements_.size(), 0.0);
  set_optimal_length_ratio(ratio);
}

void EmbeddedFibers::set_optimal_length_ratio(double ratio) {
  if (!(std::isfinite(ratio) && ratio > 0))
    throw std::invalid_argument("fiber.optimal_length_ratio = " + std::to_string(ratio) +
                                ": must be > 0");
  for (Element& e : elements_) e.optimal_length = ratio * e.rest_length;
}

std::vector<std::array<int, 2>> EmbeddedFibers::couplings() const {
  std::set<std::array<int, 2>> pairs;
  for (const Element& e : elements_) {
    std::vector<int> nodes;
    for (int p : {e.p, e.q})
      for (int k = 0; k < points_[p].count; ++k) nodes.push_back(points_[p].node[k]);
    for (int a : nodes)
      for (int b : nodes)
        if (a < b) pairs.insert({a, b});
  }
  return {pairs.begin(), pairs.end()};
}

void EmbeddedFibers::bind(const FemModel& model) {
  entry_start_.assign(1, 0);
  entries_.clear();
  for (const Element& e : elements_) {
    // Coefficient of G in block (a, b): sum over points p, q of w_p(a) w_q(b) s_pq, s = +1 for
    // the same point, -1 across the element.
    std::vector<std::pair<std::array<int, 2>, double>> c;
    auto add = [&](int a, int b, double w) {
      if (a > b) std::swap(a, b);
      for (auto& [key, val] : c)
        if (key[0] == a && key[1] == b) {
          val += w;
          return;
        }
      c.push_back({{a, b}, w});
    };
    for (int p : {e.p, e.q})
      for (int q : {e.p, e.q}) {
        const double s = p == q ? 1.0 : -1.0;
        const Point& P = points_[p];
        const Point& Q = points_[q];
        for (int i = 0; i < P.count; ++i)
          for (int j = 0; j < Q.count; ++j) {
            // Unordered blocks: count each off-diagonal pair once (the (b, a) term is its
            // transpose, the same block).
            if (P.node[i] > Q.node[j]) continue;
            add(P.node[i], Q.node[j], s * P.weight[i] * Q.weight[j]);
          }
      }
    for (const auto& [key, val] : c) {
      if (std::abs(val) < 1e-14) continue;
      const int slot = model.node_pair_slot(key[0], key[1]);
      if (slot >= 0) entries_.push_back({slot, val});
    }
    entry_start_.push_back(static_cast<int>(entries_.size()));
  }
}

Eigen::Vector3d EmbeddedFibers::at(const Point& p, const Eigen::Matrix3Xd& x) const {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int k = 0; k < p.count; ++k) r += p.weight[k] * x.col(p.node[k]);
  return r;
}

void EmbeddedFibers::spread(const Point& p, const Eigen::Vector3d& f,
                            Eigen::Matrix3Xd* forces) const {
  for (int k = 0; k < p.count; ++k) forces->col(p.node[k]) += p.weight[k] * f;
}

Eigen::Matrix3Xd EmbeddedFibers::point_positions(const Eigen::Matrix3Xd& x) const {
  Eigen::Matrix3Xd out(3, points_.size());
  for (size_t i = 0; i < points_.size(); ++i) out.col(i) = at(points_[i], x);
  return out;
}

Eigen::Vector3d EmbeddedFibers::element_rest_midpoint(const TetMesh& mesh, int k) const {
  const Element& el = elements_[k];
  return 0.5 * (at(points_[el.p], mesh.rest) + at(points_[el.q], mesh.rest));
}

void EmbeddedFibers::contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v,
                                const ForceScales& scales, Eigen::Matrix3Xd* forces,
                                BlockSparseMatrix* matrix) {
  const double force_scale = scales.force, kv_scale = scales.kv, k_scale = scales.k,
               d_scale = scales.d;
  double sum_e = 0, sum_rate = 0, total = 0, axial = 0;
  double min_e = std::numeric_limits<double>::infinity(), max_e = -min_e;
  const double f_equal = hill_.max_isometric_force / fiber_count_;  // F0 / Nf (N)
  double* values = matrix ? matrix->values().data() : nullptr;
  for (size_t k = 0; k < elements_.size(); ++k) {
    const Element& el = elements_[k];
    const Point& P = points_[el.p];
    const Point& Q = points_[el.q];
    const Eigen::Vector3d d = at(Q, x) - at(P, x);
    const Eigen::Vector3d dv = at(Q, v) - at(P, v);
    const double l = d.norm();
    const Eigen::Vector3d u = d / l;
    const double eps = (l - el.optimal_length) / el.optimal_length;
    const double rate = u.dot(dv) / el.optimal_length;
    const double fl = force_length(hill_, eps), fv = force_velocity(hill_, rate);
    const double f_unit = element_force_.empty() ? f_equal : element_force_[k];  // N
    const double F = activation_ * fl * fv * f_unit;
    element_strain_[k] = eps;
    sum_e += eps;
    sum_rate += rate;
    min_e = std::min(min_e, eps);
    max_e = std::max(max_e, eps);
    total += F;
    if (last_of_fiber_[k]) axial += F * std::abs(u.dot(axis_));

    // Tangent G (symmetric): K_pp = K_qq = G, K_pq = -G.
    const double dF_dl = std::max(
        0.0, activation_ * force_length_slope(hill_, eps) * fv * f_unit / el.optimal_length);
    const double dF_drate =
        std::max(0.0, activation_ * fl * force_velocity_slope(hill_, rate) * f_unit);
    const Eigen::Matrix3d uu = u * u.transpose();
    const Eigen::Matrix3d G = (F / l) * (Eigen::Matrix3d::Identity() - uu) + dF_dl * uu;
    // Force on P toward Q, minus kv_scale K v (K v on P is G (v_P - v_Q) = -G dv).
    const Eigen::Vector3d fP = force_scale * F * u + kv_scale * (G * dv);
    spread(P, fP, forces);
    spread(Q, -fP, forces);
    if (values == nullptr) continue;
    const Eigen::Matrix3d J = k_scale * G + (d_scale * dF_drate / el.optimal_length) * uu;
    for (int e = entry_start_[k]; e < entry_start_[k + 1]; ++e) {
      double* out = values + 9 * (entries_[e].slot >> 1);
      const double c = entries_[e].coefficient;
      for (int i = 0; i < 9; ++i) out[i] += c * J(i / 3, i % 3);
    }
  }
  const double n = static_cast<double>(elements_.size());
  stats_ = {sum_e / n, min_e, max_e, sum_rate / n};
  contractile_force_ = total / elements_per_fiber_;
  axial_force_ = axial;
}

}  // namespace myofem
