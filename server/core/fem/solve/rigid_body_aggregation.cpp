#include "fem/solve/rigid_body_aggregation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "fem/element/cross_product_matrix.hpp"

namespace myofem {
namespace {

/// Below this ratio of the smallest to the largest eigenvalue of an aggregate's (scaled) mode
/// Gram matrix, its six modes are taken as dependent (collinear nodes: a rotation about their
/// line moves none of them). Scaled modes of a well-shaped aggregate give ratios near 0.1-1.
constexpr double kDependentModes = 1e-8;
/// The prolongation smoother's damping, omega lambda_max(D^-1 A): 4/3, the weight that
/// minimises the high-frequency energy of the smoothed basis (Vanek, Mandel & Brezina 1996).
constexpr double kJacobiWeight = 4.0 / 3.0;
/// Power iterations for lambda_max(D^-1 A), from x_i = 1 + i mod kPowerStartPeriod.
constexpr int kPowerIterations = 30;
constexpr int kPowerStartPeriod = 7;

/// The matrix graph's neighbours of each block row; with `strength` > 0 only the strong ones,
/// ||A_IJ|| > strength sqrt(||A_II|| ||A_JJ||) (Frobenius norms).
std::vector<std::vector<int>> neighbours(const BlockSparseMatrix& A, double strength) {
  std::vector<std::vector<int>> nb(A.block_rows());
  const auto& rs = A.row_start();
  const auto& col = A.columns();
  for (int I = 0; I < A.block_rows(); ++I) {
    for (int k = rs[I]; k < rs[I + 1]; ++k) {
      const int J = col[k];
      if (J == I) continue;
      if (strength > 0 && A.block(k).norm() <= strength * std::sqrt(A.block(A.diagonal(I)).norm() *
                                                                    A.block(A.diagonal(J)).norm()))
        continue;
      nb[I].push_back(J);
      nb[J].push_back(I);
    }
  }
  return nb;
}

/// Vanek's three phases: roots whose whole neighbourhood is free make an aggregate with it;
/// the rest join a neighbouring phase-1 aggregate; what is left groups with its free neighbours.
std::vector<int> aggregate(const std::vector<std::vector<int>>& nb, int* count) {
  const int n = static_cast<int>(nb.size());
  std::vector<int> agg(n, -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    if (std::any_of(nb[i].begin(), nb[i].end(), [&](int j) { return agg[j] >= 0; })) continue;
    agg[i] = next;
    for (int j : nb[i]) agg[j] = next;
    ++next;
  }
  const std::vector<int> phase1 = agg;
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    for (int j : nb[i]) {
      if (phase1[j] >= 0) {
        agg[i] = phase1[j];
        break;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (agg[i] >= 0) continue;
    agg[i] = next;
    for (int j : nb[i])
      if (agg[j] < 0) agg[j] = next;
    ++next;
  }
  *count = next;
  return agg;
}

/// Neighbours within two hops of `nb` (once more for each further hop of an aggregate).
std::vector<std::vector<int>> squared(const std::vector<std::vector<int>>& nb) {
  std::vector<std::vector<int>> out(nb.size());
  for (size_t i = 0; i < nb.size(); ++i) {
    auto& row = out[i];
    for (int j : nb[i]) {
      row.push_back(j);
      for (int k : nb[j])
        if (k != static_cast<int>(i)) row.push_back(k);
    }
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
  return out;
}

/// Renumbers aggregates 0.. in order of first appearance (dropping emptied ones).
int renumber(std::vector<int>& agg) {
  std::vector<int> id(agg.size(), -1);
  int next = 0;
  for (int& a : agg) {
    if (id[a] < 0) id[a] = next++;
    a = id[a];
  }
  return next;
}

}  // namespace

RigidBodyAggregation::RigidBodyAggregation(const BlockSparseMatrix& pattern,
                                           const Eigen::Matrix3Xd& positions, double strength,
                                           int hops, bool smooth) {
  const int n = pattern.block_rows();
  if (hops < 1) throw std::invalid_argument("RigidBodyAggregation: hops must be >= 1");
  if (positions.cols() != n) {
    throw std::invalid_argument("RigidBodyAggregation: " + std::to_string(positions.cols()) +
                                " positions for " + std::to_string(n) + " block rows");
  }
  const auto nb = neighbours(pattern, 0.0);
  int count = 0;
  {
    auto strong = strength > 0 ? neighbours(pattern, strength) : nb;
    for (int hop = 1; hop < hops; ++hop) strong = squared(strong);
    aggregate_of_ = aggregate(strong, &count);
  }
  // Merge aggregates whose modes are dependent into a neighbour, until none is.
  for (bool merged = true; merged;) {
    merged = false;
    count = renumber(aggregate_of_);
    build_modes(positions);
    std::vector<Eigen::Matrix<double, 6, 6>> gram(count, Eigen::Matrix<double, 6, 6>::Zero());
    for (int I = 0; I < n; ++I) gram[aggregate_of_[I]] += mode_[I].transpose() * mode_[I];
    for (int a = 0; a < count; ++a) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(gram[a]);
      if (eig.eigenvalues()(0) > kDependentModes * eig.eigenvalues()(5)) continue;
      int into = -1;
      for (int I = 0; I < n && into < 0; ++I) {
        if (aggregate_of_[I] != a) continue;
        for (int J : nb[I])
          if (aggregate_of_[J] != a) into = aggregate_of_[J];
      }
      if (into < 0) {
        throw std::invalid_argument(
            "RigidBodyAggregation: a part of the mesh with " + std::to_string(aggregate_size_[a]) +
            " free nodes is too small or too thin (collinear) to carry six rigid-body modes");
      }
      for (int& b : aggregate_of_)
        if (b == a) b = into;
      merged = true;
      break;  // renumber and rebuild before looking again
    }
  }

  build_patterns(pattern, smooth ? nb : std::vector<std::vector<int>>(n), nb);
  if (smooth) this->smooth(pattern);
}

void RigidBodyAggregation::build_patterns(const BlockSparseMatrix& pattern,
                                          const std::vector<std::vector<int>>& nb,
                                          const std::vector<std::vector<int>>& full) {
  const int n = pattern.block_rows();
  const int count = aggregate_count();
  const auto& rs = pattern.row_start();
  const auto& col = pattern.columns();

  lower_start_.assign(n + 1, 0);
  for (int k = 0; k < pattern.block_count(); ++k) ++lower_start_[col[k] + 1];
  for (int I = 0; I < n; ++I) lower_start_[I + 1] += lower_start_[I] - 1;  // minus the diagonal
  lower_column_.resize(lower_start_[n]);
  lower_block_.resize(lower_start_[n]);
  std::vector<int> fill(lower_start_.begin(), lower_start_.end() - 1);
  for (int J = 0; J < n; ++J) {
    for (int k = rs[J] + 1; k < rs[J + 1]; ++k) {
      lower_column_[fill[col[k]]] = J;
      lower_block_[fill[col[k]]++] = k;
    }
  }

  // P's row I reaches the aggregates of I and of its neighbours (`nb`: empty lists for an
  // unsmoothable P); P starts as T.
  p_start_.assign(1, 0);
  p_aggregate_.clear();
  for (int I = 0; I < n; ++I) {
    std::vector<int> row{aggregate_of_[I]};
    for (int J : nb[I]) row.push_back(aggregate_of_[J]);
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    p_aggregate_.insert(p_aggregate_.end(), row.begin(), row.end());
    p_start_.push_back(static_cast<int>(p_aggregate_.size()));
  }
  p_block_.assign(p_aggregate_.size(), Block36::Zero());
  for (int I = 0; I < n; ++I) {
    for (int e = p_start_[I]; e < p_start_[I + 1]; ++e)
      if (p_aggregate_[e] == aggregate_of_[I]) p_block_[e] = mode_[I];
  }

  // Ac couples a and b when P's row I reaches a and (A P)'s row I reaches b.
  std::vector<std::vector<int>> pairs(count);
  std::vector<int> reach;
  for (int I = 0; I < n; ++I) {
    reach.assign(p_aggregate_.begin() + p_start_[I], p_aggregate_.begin() + p_start_[I + 1]);
    for (int L : full[I])
      reach.insert(reach.end(), p_aggregate_.begin() + p_start_[L],
                   p_aggregate_.begin() + p_start_[L + 1]);
    for (int e = p_start_[I]; e < p_start_[I + 1]; ++e)
      for (int b : reach)
        if (p_aggregate_[e] <= b) pairs[p_aggregate_[e]].push_back(b);
  }
  coarse_start_.assign(1, 0);
  coarse_column_.clear();
  std::vector<std::vector<int>> upper(2 * count);
  for (int a = 0; a < count; ++a) {
    auto& row = pairs[a];
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    coarse_column_.insert(coarse_column_.end(), row.begin(), row.end());
    coarse_start_.push_back(static_cast<int>(coarse_column_.size()));
    // Aggregate a owns block rows 2a (translations) and 2a + 1 (rotations).
    for (int b : row) {
      upper[2 * a].push_back(2 * b);
      upper[2 * a].push_back(2 * b + 1);
      upper[2 * a + 1].push_back(2 * b + 1);
      if (a != b) upper[2 * a + 1].push_back(2 * b);
    }
    row = {};
  }
  for (auto& u : upper) std::sort(u.begin(), u.end());
  coarse_pattern_ = BlockSparseMatrix(upper);
  coarse_blocks_.resize(coarse_column_.size());
  for (int a = 0; a < count; ++a) {
    for (int e = coarse_start_[a]; e < coarse_start_[a + 1]; ++e) {
      const int b = coarse_column_[e];
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q)
          coarse_blocks_[e][2 * p + q] =
              2 * a + p <= 2 * b + q ? coarse_pattern_.find(2 * a + p, 2 * b + q) : -1;
    }
  }
}

RigidBodyAggregation::Workspace RigidBodyAggregation::make_workspace() const {
  const int count = aggregate_count();
  return {.coarse = std::vector<Block66>(coarse_column_.size(), Block66::Zero()),
          .row = std::vector<Block36>(count, Block36::Zero()),
          .slot = std::vector<int>(count, -1),
          .touched = std::vector<int>(count, 0)};
}

int RigidBodyAggregation::coarse_index(int a, int b) const {
  const auto first = coarse_column_.begin() + coarse_start_[a];
  const auto last = coarse_column_.begin() + coarse_start_[a + 1];
  return static_cast<int>(std::lower_bound(first, last, b) - coarse_column_.begin());
}

void RigidBodyAggregation::build_modes(const Eigen::Matrix3Xd& positions) {
  const int n = static_cast<int>(aggregate_of_.size());
  const int count = 1 + *std::max_element(aggregate_of_.begin(), aggregate_of_.end());
  aggregate_size_.assign(count, 0);
  Eigen::Matrix3Xd centroid = Eigen::Matrix3Xd::Zero(3, count);
  for (int I = 0; I < n; ++I) {
    centroid.col(aggregate_of_[I]) += positions.col(I);
    ++aggregate_size_[aggregate_of_[I]];
  }
  for (int a = 0; a < count; ++a) centroid.col(a) /= aggregate_size_[a];
  // Rotation modes divided by the aggregate's RMS radius (m): all six columns of a like size,
  // which keeps the coarse matrix well scaled for its single-precision solve.
  std::vector<double> radius2(count, 0.0);
  for (int I = 0; I < n; ++I)
    radius2[aggregate_of_[I]] += (positions.col(I) - centroid.col(aggregate_of_[I])).squaredNorm();
  mode_.resize(n);
  for (int I = 0; I < n; ++I) {
    const int a = aggregate_of_[I];
    const double rms = std::sqrt(radius2[a] / aggregate_size_[a]);
    const Eigen::Vector3d d = positions.col(I) - centroid.col(a);
    mode_[I].leftCols<3>().setIdentity();
    // omega x d = -[d]x omega; a single-node aggregate (rms 0) keeps zero rotation columns,
    // which the Gram check above rejects.
    mode_[I].rightCols<3>() =
        rms > 0 ? Eigen::Matrix3d(-cross_product_matrix(d) / rms) : Eigen::Matrix3d::Zero();
  }
}

void RigidBodyAggregation::smooth(const BlockSparseMatrix& A) {
  const int n = A.block_rows();
  std::vector<Eigen::Matrix3d> diagonal_inverse;
  A.invert_diagonal_blocks(&diagonal_inverse);
  // lambda_max(D^-1 A) by power iteration from a fixed, non-symmetric start (deterministic).
  Eigen::VectorXd x(A.rows()), y(A.rows());
  for (int i = 0; i < A.rows(); ++i) x[i] = 1.0 + (i % kPowerStartPeriod);
  double lambda = 1;
  for (int it = 0; it < kPowerIterations; ++it) {
    x /= x.norm();
    A.multiply(x.data(), y.data());
    for (int I = 0; I < n; ++I) x.segment<3>(3 * I) = diagonal_inverse[I] * y.segment<3>(3 * I);
    lambda = x.norm();
  }
  const double omega = kJacobiWeight / lambda;
  const auto& rs = A.row_start();
  const auto& col = A.columns();
  auto entry = [&](int I, int a) {
    const auto first = p_aggregate_.begin() + p_start_[I];
    return static_cast<int>(std::lower_bound(first, p_aggregate_.begin() + p_start_[I + 1], a) -
                            p_aggregate_.begin());
  };
  for (int I = 0; I < n; ++I) {
    for (int e = p_start_[I]; e < p_start_[I + 1]; ++e)
      p_block_[e] = p_aggregate_[e] == aggregate_of_[I] ? mode_[I] : Block36::Zero();
    const Eigen::Matrix3d w = omega * diagonal_inverse[I];
    for (int k = rs[I]; k < rs[I + 1]; ++k)
      p_block_[entry(I, aggregate_of_[col[k]])] -= w * A.block(k) * mode_[col[k]];
    for (int e = lower_start_[I]; e < lower_start_[I + 1]; ++e) {
      const int J = lower_column_[e];
      p_block_[entry(I, aggregate_of_[J])] -= w * A.block(lower_block_[e]).transpose() * mode_[J];
    }
  }
}

void RigidBodyAggregation::galerkin(const BlockSparseMatrix& A, BlockSparseMatrix* Ac,
                                    Workspace& work) const {
  for (Block66& c : work.coarse) c.setZero();
  const auto& rs = A.row_start();
  const auto& col = A.columns();
  int touched = 0;
  // Row I of A P, gathered by aggregate into work.row (work.slot: where, -1 if untouched).
  auto gather = [&](const Eigen::Matrix3d& a_il, int L) {
    for (int e = p_start_[L]; e < p_start_[L + 1]; ++e) {
      const int b = p_aggregate_[e];
      int& slot = work.slot[b];
      if (slot < 0) {
        slot = touched;
        work.touched[touched++] = b;
        work.row[slot].setZero();
      }
      work.row[slot].noalias() += a_il * p_block_[e];
    }
  };
  for (int I = 0; I < A.block_rows(); ++I) {
    touched = 0;
    for (int k = rs[I]; k < rs[I + 1]; ++k) gather(A.block(k), col[k]);
    for (int e = lower_start_[I]; e < lower_start_[I + 1]; ++e)
      gather(A.block(lower_block_[e]).transpose(), lower_column_[e]);
    for (int e = p_start_[I]; e < p_start_[I + 1]; ++e) {
      const int a = p_aggregate_[e];
      for (int t = 0; t < touched; ++t) {
        const int b = work.touched[t];
        if (a <= b)
          work.coarse[coarse_index(a, b)].noalias() += p_block_[e].transpose() * work.row[t];
      }
    }
    for (int t = 0; t < touched; ++t) work.slot[work.touched[t]] = -1;
  }
  for (size_t e = 0; e < coarse_blocks_.size(); ++e) {
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q)
        if (coarse_blocks_[e][2 * p + q] >= 0)
          Ac->block(coarse_blocks_[e][2 * p + q]) = work.coarse[e].block<3, 3>(3 * p, 3 * q);
  }
}

void RigidBodyAggregation::restrict_to(const double* r, double* rc) const {
  Eigen::Map<Eigen::VectorXd>(rc, 6 * aggregate_count()).setZero();
  for (size_t I = 0; I + 1 < p_start_.size(); ++I) {
    const Eigen::Map<const Eigen::Vector3d> ri(r + 3 * I);
    for (int e = p_start_[I]; e < p_start_[I + 1]; ++e)
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(rc + 6 * p_aggregate_[e]) +=
          p_block_[e].transpose() * ri;
  }
}

void RigidBodyAggregation::prolong_add(const double* ec, double* x) const {
  for (size_t I = 0; I + 1 < p_start_.size(); ++I) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int e = p_start_[I]; e < p_start_[I + 1]; ++e)
      sum += p_block_[e] * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(ec + 6 * p_aggregate_[e]);
    Eigen::Map<Eigen::Vector3d>(x + 3 * I) += sum;
  }
}

}  // namespace myofem
