#pragma once
// The fibers and their field for ParaView: what `myofemd fibers` writes so a user inspects a
// muscle's fibers before simulating it.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mesh/fiber_layout.hpp"
#include "mesh/tet_mesh.hpp"

namespace myofem::io {

/// The fibers as VTK polylines (m), one cell per fiber with cell data "fiber" (its index) and
/// "force_share" (unitless). @throws std::runtime_error if the file cannot be written.
void write_vtu_fibers(const std::string& path, const FiberLayout& fibers);

/// The volume mesh with cell data "region" (tissue), "material_region" (`material_region`, an
/// index per tet) and "fiber_direction" (`tet_direction`, a unit vector per tet), and point
/// data "potential" (`potential`, per node, 0 at the origin .. 1): a FiberField's.
void write_vtu_fiber_field(const std::string& path, const TetMesh& mesh,
                           const std::vector<int>& material_region,
                           const Eigen::VectorXd& potential, const Eigen::Matrix3Xd& tet_direction);

}  // namespace myofem::io
