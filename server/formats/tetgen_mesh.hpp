#pragma once
// TetGen's native output: FILE.node and FILE.ele (as written by `tetgen -p`), regions from the
// element attribute (`tetgen -A`).

#include <string>

#include "mesh/tet_mesh.hpp"

namespace myofem::io {

/// Reads `base`.node and `base`.ele. TetGen numbers nodes from 0 or 1 (either is accepted); its
/// tets have this project's positive orientation already. A region attribute of 1 or 0 is muscle, 2
/// tendon; no attribute means muscle.
/// @throws std::runtime_error "FILE:LINE: what" for malformed files, bad node references, other
/// attributes, or tets that are inverted or degenerate even after TetGen's reordering.
TetMesh read_tetgen(const std::string& base);

}  // namespace myofem::io
