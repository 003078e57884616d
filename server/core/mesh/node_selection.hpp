#pragma once
// Geometric selections of surface nodes: how an attachment (origin, insertion) is named on a mesh
// that has no physical surface groups for it.

#include <string>
#include <variant>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem {

/// Surface nodes within `distance` (m) of the plane through `point` with normal `normal`.
struct PlaneSelection {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< any length > 0
  double distance = 0;                                ///< m, >= 0
};

/// Surface nodes inside the axis-aligned box [min, max] (m).
struct BoxSelection {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< m
};

/// Surface nodes within `radius` (m) of `centre`.
struct SphereSelection {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m
  double radius = 0;                                 ///< m, > 0
};

using NodeSelection = std::variant<PlaneSelection, BoxSelection, SphereSelection>;

/// Checks a selection's numbers (finite, a non-zero normal, non-negative sizes, min <= max).
/// @throws std::invalid_argument naming `name` and the field.
void validate_selection(const NodeSelection& s, const std::string& name);

/// The nodes of `surface_nodes` (mesh node indices) whose rest positions `selection` holds, in
/// increasing order.
std::vector<int> select_nodes(const TetMesh& mesh, const std::vector<int>& surface_nodes,
                              const NodeSelection& selection);

}  // namespace myofem
