#pragma once
// A muscle as data (docs/muscles.md): a tet mesh with named material regions,
// named attachments and its fibers. The paper's spindle is one instance (paper_muscle.hpp); a
// mesh file with a computed fiber field is another (server/setup/muscle_loader.hpp). Everything
// downstream - MuscleSimulator, the daemon, the dashboard - takes this and nothing else.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/element/material.hpp"
#include "mesh/fiber_layout.hpp"
#include "mesh/tet_mesh.hpp"

namespace myofem {

/// A named set of tets with one material. `tissue` colours it (muscle or tendon) and says
/// whether fibers may run through it (muscle only).
struct MaterialRegion {
  std::string name;
  Material material{};
  Region tissue = Region::kMuscle;
};

/// How an attachment's nodes move: held where they are, or driven rigidly by a motion (a
/// muscle-tendon length change or a joint angle: MuscleSimulator::set_motion).
enum class AttachmentKind {
  kFixed,        ///< held at rest
  kTranslation,  ///< the insertion only: moved along the line of action by the length change
  kRotation,     ///< turned about joint_axis through joint_center by the angle change
};

/// A free tendon from an attachment to a point on its bone (sim/free_tendon.hpp): the
/// attachment's nodes are then free, tied to `anchor` by the tendon, and the anchor, not the
/// nodes, moves as the attachment's kind says.
struct AttachmentTendon {
  double stiffness = 0;  ///< N/m, of the whole tendon; 0: no tendon (the nodes are held)
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< m, at rest: where the tendon inserts
};

/// A named set of surface nodes, held or driven (either way eliminated from the FEM system as
/// fixed nodes whose velocity is prescribed), or tied by a tendon to a held or driven point.
struct Attachment {
  std::string name;
  std::vector<int> nodes;  ///< mesh node indices, increasing
  AttachmentKind kind = AttachmentKind::kFixed;
  Eigen::Vector3d joint_axis = Eigen::Vector3d::UnitX();   ///< kRotation: unit axis
  Eigen::Vector3d joint_center = Eigen::Vector3d::Zero();  ///< kRotation: a point on it (m)
  AttachmentTendon tendon{};                               ///< the insertion only
  /// Its nodes are free, pulled by a tendon (tendon.stiffness > 0), not held.
  bool tied() const { return tendon.stiffness > 0; }
};

struct MuscleDefinition {
  std::string name = "muscle";
  TetMesh mesh;                         ///< rest positions (m); mesh.region is each tet's tissue
  std::vector<MaterialRegion> regions;  ///< at least one
  std::vector<int> region_of_tet;       ///< index into regions, one per tet
  /// attachments[0] is the origin, attachments[1] the insertion (the tendon force is its
  /// reaction, or its tendon's pull when tied), any further ones are also fixed.
  std::vector<Attachment> attachments;
  FiberLayout fibers;
  /// Unit vector of the muscle's line of action, origin to insertion: the tendon force is the
  /// insertion's reaction along it.
  Eigen::Vector3d line_of_action = Eigen::Vector3d::UnitZ();

  const Attachment& origin() const { return attachments[0]; }
  const Attachment& insertion() const { return attachments[1]; }
  /// Material of every tet (for FemModel).
  std::vector<Material> tet_materials() const;
  /// Every held attachment's nodes (not a tied one's), attachment by attachment (the FEM's
  /// fixed nodes).
  std::vector<int> fixed_nodes() const;
  /// Where attachment `k`'s nodes start in fixed_nodes() (and in MuscleSimulator::reactions());
  /// -1 for a tied attachment.
  int fixed_column(size_t k) const;
  /// Whether an attachment is driven (not kFixed).
  bool moves() const;
};

/// Unit vector from the centroid of `from`'s nodes to that of `to`'s (rest positions).
/// @throws std::invalid_argument if the centroids coincide.
Eigen::Vector3d centroid_direction(const TetMesh& mesh, const std::vector<int>& from,
                                   const std::vector<int>& to);

/// Checks the attachments alone: at least an origin and an insertion, each non-empty with node
/// indices in range, no node in two, translation on the insertion alone, a unit joint axis and
/// a finite joint centre for a rotation, a tendon on the insertion alone, with a finite
/// stiffness >= 0 and a finite anchor off the attachment's centroid. @throws std::invalid_argument
/// naming the attachments.
void validate_attachments(const MuscleDefinition& d);

/// Checks everything a simulation relies on: the mesh (validate_mesh), one region per tet,
/// valid materials, the mesh in one piece, at least an origin and an insertion, each non-empty
/// with node indices in range, no node in two attachments, at least one fiber of >= 2 points,
/// shares positive and summing to 1, a unit line of action.
/// @throws std::invalid_argument naming the attachment, region, fiber or tet at fault.
void validate_muscle_definition(const MuscleDefinition& d);

}  // namespace myofem
