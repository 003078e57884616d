#pragma once
// Point location in a tet mesh's rest configuration: which tet holds a point, and its
// barycentric coordinates there. A uniform grid of buckets over the bounding box, each listing
// the tets whose bounding boxes overlap it; built once, queried in O(tets per bucket).

#include <array>
#include <span>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem {

/// Barycentric coordinates (unitless, summing to 1) of `x` in tet `t` at positions `rest`.
Eigen::Vector4d barycentric_coordinates(const Eigen::Matrix3Xd& rest, const Tet& t,
                                        const Eigen::Vector3d& x);

class TetLocator {
 public:
  /// @param mesh kept by reference: it must outlive the locator.
  explicit TetLocator(const TetMesh& mesh);

  struct Hit {
    int tet = -1;  ///< -1: outside every tet
    Eigen::Vector4d weights = Eigen::Vector4d::Zero();
  };
  /// The tet holding `x` (m), with a tolerance of `tolerance` on the barycentric coordinates;
  /// among several (on a shared face), the one whose smallest coordinate is largest.
  Hit locate(const Eigen::Vector3d& x, double tolerance = 1e-10) const;

  /// Every tet whose bounding box overlaps the bucket of `x`, in increasing index order (a
  /// superset of the tets holding `x`; empty outside the mesh's bounding box).
  std::span<const int> candidates(const Eigen::Vector3d& x) const;

  /// A typical edge length of the mesh (m): the cube root of the mean tet volume times 2.
  double typical_edge() const { return typical_edge_; }

 private:
  const TetMesh& mesh_;
  Eigen::Vector3d origin_;
  double cell_ = 1;
  std::array<int, 3> dims_{};
  std::vector<int> start_;  // CSR over buckets
  std::vector<int> tets_;
  double typical_edge_ = 0;
};

}  // namespace myofem
