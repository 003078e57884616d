#pragma once
// Fiber lines through a direction field: from each seed, RK4 streamlines forward (toward the
// insertion) and backward (toward the origin) until they leave the contractile tets, then
// resampled into equal Hill elements.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fiber/fiber_field.hpp"
#include "mesh/tet_locator.hpp"

namespace myofem {

struct FiberTraceOptions {
  int elements = 10;           ///< Hill elements per fiber (>= 1)
  double step_fraction = 0.2;  ///< RK4 step over the mesh's typical edge (unitless)
  /// A line that leaves the contractile tets through the outer surface (not into another
  /// region) ends well only within this many typical edges of the attachment it heads for.
  double attachment_reach = 3.0;
};

/// Where the fibers end and what they run through.
struct FiberTraceDomain {
  const TetMesh* mesh = nullptr;
  const TetLocator* locator = nullptr;
  const FiberField* field = nullptr;
  const std::vector<char>* contractile_tet = nullptr;  ///< per tet, non-zero: fibers run there
  const std::vector<int>* origin = nullptr;            ///< nodes
  const std::vector<int>* insertion = nullptr;         ///< nodes
};

/// One traced line per seed, origin end first, `elements + 1` points equally spaced along it
/// (m, rest configuration), every point inside a contractile tet.
/// @throws std::invalid_argument naming the fiber (its seed) that leaves the mesh far from the
///   attachment it heads for, or never reaches it.
std::vector<std::vector<Eigen::Vector3d>> trace_fibers(const FiberTraceDomain& domain,
                                                       const std::vector<Eigen::Vector3d>& seeds,
                                                       const FiberTraceOptions& options);

/// Points (m) equally spaced by arc length along `line`, `points` of them (>= 2), both ends kept.
std::vector<Eigen::Vector3d> resample_polyline(const std::vector<Eigen::Vector3d>& line,
                                               int points);

}  // namespace myofem
