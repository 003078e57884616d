#pragma once
// The paper's fusiform muscle (Berranen et al. 2014; docs/physics.md): a belly between two tendons,
// built as a stack of polar cross-sections whose prisms are split into conforming tetrahedra.

#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem {

/// Shape and resolution of the fusiform muscle. The defaults are the paper's mesh: 61 points per
/// section (centre + 5 rings x 12 sectors), belly 10 segments over 10 cm, tendons 6 segments over
/// 6 cm each, 1403 nodes and 7128 tets. The muscle axis is +z, starting at z = 0.
struct FusiformParams {
  double belly_length = 0.10;      ///< m
  double tendon_length = 0.06;     ///< m, each tendon
  double belly_radius = 0.02;      ///< m, at the belly's middle
  double junction_radius = 0.005;  ///< m, belly radius where it meets a tendon
  double tendon_radius = 0.005;    ///< m
  int rings = 5;                   ///< rings around the centre point of a section
  int sectors = 12;                ///< points per ring
  int belly_segments = 10;         ///< prism layers in the belly
  int tendon_segments = 6;         ///< prism layers in each tendon

  /// The same shape with rings, sectors and segments multiplied by `k` (about k^3 the tets).
  FusiformParams refined(int k) const;
};

/// The generated mesh and the index structure fibers and boundary conditions need.
struct FusiformMuscle {
  TetMesh mesh;
  FusiformParams params;
  int points_per_section = 0;   ///< 1 + rings * sectors
  int section_count = 0;        ///< sections along the axis, junctions shared
  int first_belly_section = 0;  ///< index of the proximal junction section
  int last_belly_section = 0;   ///< index of the distal junction section

  /// Mesh node of point `p` (0 = centre, then ring by ring) of section `s` (0 = proximal end).
  int node(int s, int p) const { return s * points_per_section + p; }
  /// Nodes of section `s`.
  std::vector<int> section_nodes(int s) const;
};

/// Radius (m) of the belly at fraction `t` in [0, 1] of its length: a spindle
/// r = r_j + (r_m - r_j) sin(pi t), r_j at both junctions and r_m at the middle.
double belly_radius_at(const FusiformParams& p, double t);

/// Builds the fusiform muscle.
/// @throws std::invalid_argument if a length or radius is not positive and finite, or a count is
/// below its minimum (rings >= 1, sectors >= 3, segments >= 1), naming the field.
FusiformMuscle make_fusiform_muscle(const FusiformParams& params = {});

}  // namespace myofem
