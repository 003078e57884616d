#pragma once
// The fibers and their field for ParaView: what `myofemd fibers` writes so a user inspects a
// muscle's fibers before simulating it.

#include <string>

#include "fiber/fiber_field.hpp"
#include "sim/muscle_definition.hpp"

namespace myofem::io {

/// The fibers as VTK polylines (m), one cell per fiber with cell data "fiber" (its index) and
/// "force_share" (unitless). @throws std::runtime_error if the file cannot be written.
void write_vtu_fibers(const std::string& path, const FiberLayout& fibers);

/// The volume mesh with cell data "region" (tissue), "material_region" (index) and
/// "fiber_direction" (unit vector), and point data "potential" (0 at the origin .. 1).
void write_vtu_fiber_field(const std::string& path, const MuscleDefinition& muscle,
                           const FiberField& field);

}  // namespace myofem::io
