#pragma once
// A muscle's contractile fibers as geometry: polylines in the mesh's frame. A mesh-level type,
// so that the fiber files (server/formats) need nothing of the model.

#include <vector>

#include <Eigen/Core>

namespace myofem {

/// The contractile fibers: polylines at rest (m), each pair of consecutive points one Hill
/// element, and each fiber's share of F0.
struct FiberLayout {
  std::vector<std::vector<Eigen::Vector3d>> lines;
  /// Per fiber, summing to 1 (unitless): the cross-sectional area it stands for over the
  /// whole. Empty: equal shares, F0 / fiber count each.
  std::vector<double> force_share;
};

}  // namespace myofem
