#pragma once
// Boundary surface of a tet mesh.

#include "mesh/tet_mesh.hpp"

namespace myofem {

/// Faces of the tetrahedra that belong to exactly one tet, wound outward, with surface vertices
/// numbered in increasing mesh-node order. Deterministic for a given mesh.
/// @throws std::invalid_argument if a face is shared by more than two tets (non-manifold mesh).
Surface extract_surface(const TetMesh& mesh);

/// Number of faces shared by exactly two tets and by more than two (must be zero for a conforming
/// mesh); the returned pair is {interior, non_manifold}.
std::pair<int, int> count_shared_faces(const TetMesh& mesh);

/// Local vertex indices of the four faces of a positively oriented tet, wound outward.
inline constexpr int kTetFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

}  // namespace myofem
