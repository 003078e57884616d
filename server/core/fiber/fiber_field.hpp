#pragma once
// A fiber direction field on any muscle mesh (Choi & Blemker 2013): the potential u of a
// Laplace problem from the origin to the insertion, fibers along its gradient. The boundary
// condition is a uniform flux over each attachment's area (into the muscle at the origin, out
// at the insertion, zero through the rest of the surface), not u held at 0 and 1 on the
// attachments' nodes: on a real biceps that leaves the belly almost flat, the whole drop in the
// thin tendon tips (measured: u ~ 0.72 over the whole belly), while a flux spreads it along the
// muscle.
//
//   -div grad u = 0 in the mesh,  grad u . n = -1 / A_origin on the origin's faces,
//   +1 / A_insertion on the insertion's, 0 elsewhere; u pinned at one node, then rescaled to
//   [0, 1]. Linear tets: the gradient is constant per tet; a node's direction is the
//   volume-weighted mean of its tets' (on the surface between the attachments, with its
//   normal part removed: the flux condition), interpolated linearly for tracing.

#include <vector>

#include <Eigen/Core>

#include "mesh/tet_mesh.hpp"

namespace myofem {

struct FiberField {
  Eigen::VectorXd potential;       ///< per node, 0 (origin side) .. 1 (insertion), unitless
  Eigen::Matrix3Xd tet_direction;  ///< unit, per tet: grad u / |grad u|
  /// unit, per node: volume-weighted mean of its tets', tangent on the lateral surface
  Eigen::Matrix3Xd node_direction;
};

/// Solves the flux problem above on the whole mesh (through CHOLMOD). An attachment's area is
/// that of the surface triangles whose three nodes it holds.
/// @throws std::invalid_argument if an attachment holds no whole surface triangle (naming
///   `origin_name` or `insertion_name`), or the potential has no spread (the two coincide).
FiberField solve_laplace_fiber_field(const TetMesh& mesh, const Surface& surface,
                                     const std::vector<int>& origin,
                                     const std::vector<int>& insertion,
                                     const std::string& origin_name = "origin",
                                     const std::string& insertion_name = "insertion");

/// A constant direction everywhere (unit `direction`), the potential its projection rescaled to
/// [0, 1]. @throws std::invalid_argument for a zero or non-finite direction.
FiberField constant_fiber_field(const TetMesh& mesh, const Eigen::Vector3d& direction);

/// Area (m^2) of the surface triangles whose three nodes are all in `nodes`.
double attachment_area(const TetMesh& mesh, const Surface& surface, const std::vector<int>& nodes);

}  // namespace myofem
