#pragma once
// Shape quality and connectivity of a tet mesh, checked when a muscle is loaded: a mesh
// generator's slivers stiffen the system and slow the solver long before they invert.

#include <string>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem {

/// The worst elements of a mesh by two standard measures.
struct MeshQuality {
  /// Longest edge over 2 sqrt(6) times the inradius: 1 for the regular tetrahedron, growing
  /// without bound as a tet flattens (unitless).
  double worst_aspect_ratio = 1;
  int worst_aspect_tet = -1;  ///< index of the tet with worst_aspect_ratio
  /// Smallest dihedral angle between two faces of one tet (degrees; 70.5 for the regular tet).
  double min_dihedral_deg = 180;
  int min_dihedral_tet = -1;  ///< index of the tet with min_dihedral_deg
};

/// Quality limits past which a loaded mesh earns a warning (the host logs it).
struct MeshQualityLimits {
  double max_aspect_ratio = 20;   ///< unitless
  double min_dihedral_deg = 2.0;  ///< degrees (the paper's own spindle has 2.3)
};

/// Aspect ratio (see MeshQuality) of tet `t` at positions `x`.
double tet_aspect_ratio(const Eigen::Matrix3Xd& x, const Tet& t);
/// Smallest of the six dihedral angles (degrees) of tet `t` at positions `x`.
double tet_min_dihedral_deg(const Eigen::Matrix3Xd& x, const Tet& t);

/// Both measures over the whole mesh at rest. @pre validate_mesh(mesh) passes.
MeshQuality mesh_quality(const TetMesh& mesh);

/// Number of pieces of the mesh: tets are connected when they share a node. A muscle must be
/// one piece (a second piece would float free of the attachments).
/// @param piece_of_tet if given, filled with each tet's piece, numbered from 0 in order of
///   their first tet.
int connected_pieces(const TetMesh& mesh, std::vector<int>* piece_of_tet = nullptr);

/// @throws std::invalid_argument "`name`: the mesh is in N pieces (tetrahedron T is not
///   connected to tetrahedron 0)..." unless the mesh is one piece.
void validate_one_piece(const TetMesh& mesh, const std::string& name);

}  // namespace myofem
