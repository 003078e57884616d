#pragma once
// A tetrahedral mesh: the geometric input to the FEM stage.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace myofem {

/// Tissue a tetrahedron belongs to. Values match the Gmsh physical groups the project writes
/// (1 = muscle, 2 = tendon).
enum class Region : std::uint8_t { kMuscle = 1, kTendon = 2 };

/// Four node indices of a tetrahedron, ordered so that the signed volume
/// ((x1 - x0) x (x2 - x0)) . (x3 - x0) / 6 is positive.
using Tet = std::array<int, 4>;

/// The boundary surface of a tet mesh. Triangles index surface vertices (not mesh nodes) and are
/// wound counter-clockwise seen from outside, so their normals point out of the solid.
struct Surface {
  std::vector<std::array<int, 3>> triangles;  ///< surface-vertex indices, outward winding
  std::vector<int> node_of_vertex;            ///< surface vertex -> mesh node
  std::vector<Region> region_of_triangle;     ///< region of the tet each triangle bounds
};

/// A tetrahedral mesh in its rest configuration.
struct TetMesh {
  Eigen::Matrix3Xd rest;       ///< node rest positions (m), one column per node
  std::vector<Tet> tets;       ///< positively oriented tetrahedra
  std::vector<Region> region;  ///< one per tet

  int node_count() const { return static_cast<int>(rest.cols()); }
  int tet_count() const { return static_cast<int>(tets.size()); }
};

/// Signed volume (m^3) of tet `t` at positions `x` (3 x N); positive for a valid orientation.
double signed_volume(const Eigen::Ref<const Eigen::Matrix3Xd>& x, const Tet& t);

/// Checks a mesh for use by the FEM: at least one tet, finite coordinates, node indices in range,
/// no repeated node in a tet, every tet with positive volume above `min_volume` (m^3), one region
/// per tet.
/// @throws std::invalid_argument naming the first offending node or element (0-based) and the
/// accepted range; `what_context` (e.g. a file name) starts the message.
void validate_mesh(const TetMesh& mesh, const std::string& what_context = "mesh",
                   double min_volume = 0.0);

/// Total volume (m^3) of the mesh at positions `x` (3 x N).
double mesh_volume(const TetMesh& mesh, const Eigen::Ref<const Eigen::Matrix3Xd>& x);

}  // namespace myofem
