#pragma once
// Builds the muscle a simulation config describes: reads or generates the mesh, scales it,
// assigns material regions by volume group, selects the attachments, checks the mesh's quality
// and computes or reads the fibers. The one path from a config to a MuscleDefinition, for the
// paper's generated spindle and a subject's meshed muscle alike.

#include <optional>
#include <string>
#include <vector>

#include "fiber/fiber_field.hpp"
#include "mesh/mesh_quality.hpp"
#include "setup/simulation_config.hpp"
#include "sim/muscle_definition.hpp"

namespace myofem::io {

struct LoadedMuscle {
  MuscleDefinition definition;
  std::string mesh_source;            ///< "fusiform generator, refine 1" or the file
  MeshQuality quality;                ///< at rest, after scaling
  std::vector<std::string> warnings;  ///< quality past MeshQualityLimits: the host logs them
  std::optional<FiberField> field;    ///< for traced fibers (laplace, constant)
  std::vector<double> seed_area;      ///< m^2 per traced fiber (its cross-section)
  double seed_level = 0;              ///< the potential's level the seeds lie on
};

/// @param name the muscle's name (the daemon's; "muscle" offline).
/// @throws std::runtime_error "FILE:LINE: ..." naming the config key (attachments.origin,
///   materials.x, fiber.source, mesh.scale) or the mesh file's line, for: an unreadable or
///   malformed mesh, an unknown mesh extension, a named group the file does not have, an empty
///   attachment, attachments that touch, a mesh in pieces, a muscle whose size the scale puts
///   outside 1 mm .. 2 m, fibers that leave the mesh or never reach the insertion.
LoadedMuscle load_muscle(const RunConfig& cfg, const std::string& name = "muscle");

}  // namespace myofem::io
