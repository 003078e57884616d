#pragma once
// A tet mesh with the names a mesh generator gives its parts: volume groups (material regions)
// and surface groups (attachments), as Gmsh's physical groups do. What a muscle definition is
// built from, whether the mesh was generated or read from a file.

#include <map>
#include <string>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem {

struct LabelledMesh {
  TetMesh mesh;  ///< mesh.region: the tissue the source says (muscle unless named "tendon")
  std::vector<std::string> volume_groups;  ///< names of the volume groups
  std::vector<int> group_of_tet;           ///< index into volume_groups, or -1 for no group
  /// Surface group name -> the mesh nodes of its triangles, increasing.
  std::map<std::string, std::vector<int>> surface_groups;
};

/// The fusiform generator's mesh labelled as `myofemd mesh fusiform` writes it: volumes
/// "muscle" (the belly) and "tendon", surfaces "origin" (the first section, z = 0) and
/// "insertion" (the last).
struct FusiformMuscle;
LabelledMesh labelled_fusiform(const FusiformMuscle& m);

}  // namespace myofem
