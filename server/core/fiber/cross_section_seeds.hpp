#pragma once
// Where traced fibers start: points spread over a cross-section of the muscle, the level set
// u = level of the fiber potential (perpendicular to the fibers, so its area is their
// physiological cross-section), each standing for the part of the section nearest to it.

#include <vector>

#include <Eigen/Core>

#include "mesh/tet_mesh.hpp"

namespace myofem {

struct CrossSectionSeeds {
  std::vector<Eigen::Vector3d> points;  ///< m, each inside a contractile tet, on the level set
  std::vector<double> area;             ///< m^2 of the section each point stands for
  double total_area = 0;                ///< m^2
};

/// Area (m^2) of the level set `potential` = `level` within the contractile tets.
double cross_section_area(const TetMesh& mesh, const Eigen::VectorXd& potential,
                          const std::vector<char>& contractile_tet, double level);

/// The level in (0, 1), on a grid of `levels` steps, whose cross-section is the largest: where
/// the muscle's fibers stand side by side (the belly), not where they converge (the tips carry
/// most of the potential's drop, so the middle level may lie in a tendon tip).
double widest_cross_section_level(const TetMesh& mesh, const Eigen::VectorXd& potential,
                                  const std::vector<char>& contractile_tet, int levels = 50);

/// Cuts the contractile tets (`contractile_tet[e]` != 0) at `potential` (per node) = `level`
/// into triangles (split until each seed's share holds about 16), then places `count` seeds by
/// farthest-point sampling refined by area-weighted Lloyd iterations (deterministic), each
/// snapped to the centroid of one of its triangles.
/// @throws std::invalid_argument if the level set misses the contractile tets.
CrossSectionSeeds seed_cross_section(const TetMesh& mesh, const Eigen::VectorXd& potential,
                                     const std::vector<char>& contractile_tet, double level,
                                     int count);

}  // namespace myofem
