#pragma once
// Structured box meshes for tests: each hexahedral cell split into 6 tets around its main
// diagonal (Kuhn), conforming across cells.

#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem::test {

/// Box [0, lx] x [0, ly] x [0, lz] (m) with nx x ny x nz cells, all region muscle.
/// Node (i, j, k) has index i + (nx + 1) * (j + (ny + 1) * k).
TetMesh make_box_mesh(double lx, double ly, double lz, int nx, int ny, int nz);

/// Nodes whose coordinate `axis` equals `value` (within 1e-12 m).
std::vector<int> nodes_where(const TetMesh& mesh, int axis, double value);

}  // namespace myofem::test
