#include "mesh/tet_locator.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace myofem {
namespace {

// Buckets per tet, on average: a few tets in each keeps queries short.
constexpr double kTetsPerBucket = 2.0;
constexpr int kMaxBucketsPerAxis = 512;

}  // namespace

Eigen::Vector4d barycentric_coordinates(const Eigen::Matrix3Xd& rest, const Tet& t,
                                        const Eigen::Vector3d& x) {
  Eigen::Matrix3d D;
  for (int k = 0; k < 3; ++k) D.col(k) = rest.col(t[k + 1]) - rest.col(t[0]);
  const Eigen::Vector3d w = D.inverse() * (x - rest.col(t[0]));
  return {1 - w.sum(), w[0], w[1], w[2]};
}

TetLocator::TetLocator(const TetMesh& mesh) : mesh_(mesh) {
  const Eigen::Vector3d lo = mesh.rest.rowwise().minCoeff(), hi = mesh.rest.rowwise().maxCoeff();
  const Eigen::Vector3d size = (hi - lo).cwiseMax(1e-12);
  const double volume = std::abs(mesh_volume(mesh, mesh.rest));
  typical_edge_ = 2.0 * std::cbrt(volume / std::max(1, mesh.tet_count()));
  // Cubic cells holding about kTetsPerBucket tets of the bounding box's volume.
  cell_ = std::cbrt(size.prod() * kTetsPerBucket / std::max(1, mesh.tet_count()));
  for (int k = 0; k < 3; ++k) {
    dims_[k] = std::clamp(static_cast<int>(std::ceil(size[k] / cell_)), 1, kMaxBucketsPerAxis);
  }
  cell_ = std::max({size[0] / dims_[0], size[1] / dims_[1], size[2] / dims_[2]});
  origin_ = lo;
  const int buckets = dims_[0] * dims_[1] * dims_[2];
  auto index = [&](const Eigen::Vector3d& x, int k) {
    return std::clamp(static_cast<int>((x[k] - origin_[k]) / cell_), 0, dims_[k] - 1);
  };
  std::vector<std::array<int, 6>> range(mesh.tets.size());
  std::vector<int> count(buckets + 1, 0);
  for (int e = 0; e < mesh.tet_count(); ++e) {
    Eigen::Vector3d a = mesh.rest.col(mesh.tets[e][0]), b = a;
    for (int k = 1; k < 4; ++k) {
      a = a.cwiseMin(mesh.rest.col(mesh.tets[e][k]));
      b = b.cwiseMax(mesh.rest.col(mesh.tets[e][k]));
    }
    range[e] = {index(a, 0), index(a, 1), index(a, 2), index(b, 0), index(b, 1), index(b, 2)};
    for (int i = range[e][0]; i <= range[e][3]; ++i)
      for (int j = range[e][1]; j <= range[e][4]; ++j)
        for (int k = range[e][2]; k <= range[e][5]; ++k) ++count[(i * dims_[1] + j) * dims_[2] + k];
  }
  start_.assign(buckets + 1, 0);
  for (int b = 0; b < buckets; ++b) start_[b + 1] = start_[b] + count[b];
  tets_.resize(start_[buckets]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int e = 0; e < mesh.tet_count(); ++e)
    for (int i = range[e][0]; i <= range[e][3]; ++i)
      for (int j = range[e][1]; j <= range[e][4]; ++j)
        for (int k = range[e][2]; k <= range[e][5]; ++k)
          tets_[fill[(i * dims_[1] + j) * dims_[2] + k]++] = e;
}

std::span<const int> TetLocator::candidates(const Eigen::Vector3d& x) const {
  int cell[3];
  for (int k = 0; k < 3; ++k) {
    const double c = (x[k] - origin_[k]) / cell_;
    if (!(c >= -1e-9 * dims_[k] && c <= dims_[k] * (1 + 1e-9))) return {};
    cell[k] = std::clamp(static_cast<int>(c), 0, dims_[k] - 1);
  }
  const int b = (cell[0] * dims_[1] + cell[1]) * dims_[2] + cell[2];
  return {tets_.data() + start_[b], static_cast<size_t>(start_[b + 1] - start_[b])};
}

TetLocator::Hit TetLocator::locate(const Eigen::Vector3d& x, double tolerance) const {
  Hit hit;
  double best = -tolerance;
  for (int e : candidates(x)) {
    const Eigen::Vector4d w = barycentric_coordinates(mesh_.rest, mesh_.tets[e], x);
    if (w.minCoeff() >= best) {
      best = w.minCoeff();
      hit.tet = e;
      hit.weights = w;
    }
  }
  return hit;
}

}  // namespace myofem
