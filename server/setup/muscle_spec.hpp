#pragma once
// The muscle a simulation config names (its mesh, material regions, attachments and fiber
// source), as read from the YAML, before any file is opened. muscle_loader.hpp builds the
// MuscleDefinition from it.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fem/element/material.hpp"
#include "mesh/node_selection.hpp"
#include "mesh/tet_mesh.hpp"
#include "sim/muscle_definition.hpp"

namespace myofem::io {

class YamlReader;

/// materials.<name>: the tets of the volume group <name> ("default": tets in no group).
struct RegionSpec {
  std::string name;
  Material material{};
  Region tissue = Region::kMuscle;  ///< tissue: muscle | tendon (default: tendon if so named)
  /// box: {min, max} (the mesh file's units): the tets whose centroid lies inside, whatever
  /// their volume group (a mesh of one group made two: a belly's distal aponeurosis)
  std::optional<BoxSelection> box{};
};

/// attachments.<name>: a physical surface group, or a geometric selection (in the mesh file's
/// units, scaled with it).
struct AttachmentSpec {
  std::string name;
  std::string surface;                    ///< group name, or empty
  std::optional<NodeSelection> geometry;  ///< when not a group
  /// insertion only: the tendon's direction (any length), when it is not the line joining the
  /// attachments' centroids (a pennate block pulls on a tendon at an angle to its fibers).
  std::optional<Eigen::Vector3d> line_of_action;
  /// kind: fixed | driven; motion (driven): translation (the insertion, along the line of
  /// action) | rotation (about joint_axis through joint_center, in the mesh file's units).
  AttachmentKind kind = AttachmentKind::kFixed;
  Eigen::Vector3d joint_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d joint_center = Eigen::Vector3d::Zero();
  /// insertion only: tendon.to (a point in the mesh file's units) and tendon.stiffness_n_per_m:
  /// the nodes tied to the point by a free tendon (sim/free_tendon.hpp) rather than held.
  std::optional<Eigen::Vector3d> tendon_to{};
  double tendon_stiffness = 0;  ///< N/m
};

enum class FiberSource {
  kGenerator,  ///< the fusiform generator's 61 section-point fibers (generated meshes only)
  kLaplace,    ///< traced through the Laplace flux field, origin to insertion
  kFile,       ///< polylines from a CSV file (fiber,x,y,z[,share])
  kConstant,   ///< traced along one direction
};

struct MuscleSpec {
  /// mesh.file (.msh, .node/.ele or .vtu) resolved against the config's folder; empty: generate
  std::string mesh_file;
  int refine = 1;                   ///< mesh.refine of the generator
  double scale = 1.0;               ///< mesh.scale: file units to m (0.001 for mm)
  std::vector<RegionSpec> regions;  ///< in the config's order
  /// origin, insertion, then the others in the config's order.
  std::vector<AttachmentSpec> attachments;
  FiberSource fiber_source = FiberSource::kGenerator;
  int fiber_count = 61;     ///< fiber.count (traced fibers)
  int fiber_elements = 10;  ///< fiber.elements: Hill elements per traced fiber
  std::string fiber_file;   ///< fiber.file resolved against the config's folder
  Eigen::Vector3d fiber_direction = Eigen::Vector3d::UnitZ();  ///< fiber.direction
  /// Key path -> YAML line of what this spec read, for the loader's messages.
  std::map<std::string, int>* lines = nullptr;
};

/// Reads the mesh, materials and attachments sections and the fiber layout keys of the fiber
/// section into `spec` (paths relative to `config_dir`).
/// @throws std::runtime_error "FILE:LINE: ..." naming the key, for unknown keys, wrong types,
///   an attachment with no selection or two, a missing origin or insertion (for a mesh file),
///   and out-of-range counts or scales.
void read_muscle_spec(YamlReader& r, const YAML::Node& root, const std::string& config_dir,
                      MuscleSpec* spec);

/// Keys the fiber section takes for the layout (the Hill ones are read by the config).
inline const char* const kFiberLayoutKeys[] = {"source", "count", "elements", "file", "direction"};

}  // namespace myofem::io
