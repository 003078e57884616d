#pragma once
// VTK XML unstructured grids (.vtu, ASCII) as a mesh input: what `myofemd mesh fusiform --out
// X.vtu` writes and ParaView or meshio save.

#include <string>

#include "mesh/labelled_mesh.hpp"

namespace myofem::io {

/// Reads the tetrahedra (VTK type 10) of an ASCII .vtu. Vertex, line, triangle and quad cells
/// are skipped; other types are an error. Volume groups come from an integer cell array named
/// "region" (this project's: 1 muscle, 2 tendon) or "gmsh:physical" (meshio), named by their
/// value otherwise; without one, no groups (every tet "default"). No surface groups: name a
/// VTU muscle's attachments geometrically. Unused points are dropped.
/// @throws std::runtime_error "FILE:LINE: what" for a file that is not an ASCII unstructured
///   grid, counts that disagree with the data present, non-numeric or non-finite values, node
///   indices out of range, and (through validate_mesh) inverted or degenerate tets.
LabelledMesh read_vtu(const std::string& path);

}  // namespace myofem::io
