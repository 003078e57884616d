#pragma once
// Gmsh .msh files: import of ASCII formats 2.2 and 4.1 (tetrahedra with physical groups as
// regions), export as ASCII 2.2.

#include <string>

#include "mesh/labelled_mesh.hpp"
#include "mesh/tet_mesh.hpp"

namespace myofem::io {

/// Reads the tetrahedra (type 4) of a Gmsh ASCII mesh, format 2.2 or 4.1. Points, lines and
/// triangles (boundary entities) are skipped; any other element type is an error. Regions come
/// from physical groups: a group named "muscle" or "tendon" in $PhysicalNames, else physical tag
/// 1 = muscle, 2 = tendon; tets outside any physical group are muscle. Nodes that no tet uses are
/// dropped and the rest renumbered in file order.
/// @throws std::runtime_error "FILE:LINE: what" for unreadable or malformed files, unknown element
/// types or physical tags, unknown node references, non-finite coordinates, and (through
/// validate_mesh) inverted or degenerate tets or a mesh without tets.
TetMesh read_gmsh(const std::string& path);

/// Reads the same tets with their names: volume groups (physical volumes, by name or, unnamed,
/// by tag number; tets in none get -1) and surface groups (the nodes of the triangles of each
/// physical surface). A tet's tissue is tendon when its group is named "tendon".
/// @throws std::runtime_error as read_gmsh, and for a grouped triangle on a node no tet uses.
LabelledMesh read_gmsh_labelled(const std::string& path);

/// Writes a labelled mesh at positions `x` as Gmsh ASCII 2.2: its volume groups as physical
/// volumes 1, 2, ... and its surface groups as physical surfaces after them (the boundary
/// triangles whose three nodes a group holds). @throws std::runtime_error if it cannot write.
void write_gmsh_labelled(const std::string& path, const LabelledMesh& mesh,
                         const Eigen::Matrix3Xd& x);

/// Writes `mesh` at positions `x` (3 x nodes, m) as Gmsh ASCII 2.2 with physical groups
/// 1 = "muscle" and 2 = "tendon". @throws std::runtime_error if the file cannot be written.
void write_gmsh(const std::string& path, const TetMesh& mesh, const Eigen::Matrix3Xd& x);

}  // namespace myofem::io
