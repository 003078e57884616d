#include "sim/muscle_definition.hpp"

#include <cmath>
#include <stdexcept>

#include "mesh/mesh_quality.hpp"

namespace myofem {

std::vector<Material> MuscleDefinition::tet_materials() const {
  std::vector<Material> out(region_of_tet.size());
  for (size_t e = 0; e < region_of_tet.size(); ++e) out[e] = regions[region_of_tet[e]].material;
  return out;
}

int MuscleDefinition::fixed_column(size_t k) const {
  int column = 0;
  if (k < attachments.size() && attachments[k].tied()) return -1;
  for (size_t a = 0; a < k && a < attachments.size(); ++a)
    if (!attachments[a].tied()) column += static_cast<int>(attachments[a].nodes.size());
  return column;
}

std::vector<int> MuscleDefinition::fixed_nodes() const {
  std::vector<int> out;
  for (const Attachment& a : attachments)
    if (!a.tied()) out.insert(out.end(), a.nodes.begin(), a.nodes.end());
  return out;
}

bool MuscleDefinition::moves() const {
  for (const Attachment& a : attachments)
    if (a.kind != AttachmentKind::kFixed) return true;
  return false;
}

Eigen::Vector3d centroid_direction(const TetMesh& mesh, const std::vector<int>& from,
                                   const std::vector<int>& to) {
  auto centroid = [&](const std::vector<int>& nodes) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int n : nodes) c += mesh.rest.col(n);
    return Eigen::Vector3d(c / static_cast<double>(nodes.size()));
  };
  const Eigen::Vector3d d = centroid(to) - centroid(from);
  if (!(d.norm() > 0))
    throw std::invalid_argument(
        "the origin's and the insertion's centroids coincide: no line "
        "of action");
  return d.normalized();
}

void validate_attachments(const MuscleDefinition& d) {
  if (d.attachments.size() < 2)
    throw std::invalid_argument(d.name + ": an origin and an insertion attachment are required");
  std::vector<int> owner(d.mesh.node_count(), -1);
  for (size_t a = 0; a < d.attachments.size(); ++a) {
    const Attachment& at = d.attachments[a];
    if (at.nodes.empty())
      throw std::invalid_argument("attachments." + at.name + ": selects no node");
    for (int n : at.nodes) {
      if (n < 0 || n >= d.mesh.node_count())
        throw std::invalid_argument("attachments." + at.name + ": node " + std::to_string(n) +
                                    " outside the mesh");
      if (owner[n] >= 0)
        throw std::invalid_argument("attachments." + at.name + " and attachments." +
                                    d.attachments[owner[n]].name + " touch: both hold node " +
                                    std::to_string(n) + " (attachments must be disjoint)");
      owner[n] = static_cast<int>(a);
    }
    if (at.kind == AttachmentKind::kTranslation && a != 1)
      throw std::invalid_argument("attachments." + at.name +
                                  ": only the insertion is driven along the line of action "
                                  "(drive another attachment by a rotation)");
    if (at.kind == AttachmentKind::kRotation &&
        !(std::abs(at.joint_axis.norm() - 1.0) < 1e-9 && at.joint_center.allFinite()))
      throw std::invalid_argument("attachments." + at.name +
                                  ": a rotation needs a unit joint axis and a finite joint centre");
    const AttachmentTendon& t = at.tendon;
    if (t.stiffness == 0) continue;
    if (a != 1)
      throw std::invalid_argument("attachments." + at.name +
                                  ".tendon: only the insertion takes a tendon");
    if (!(t.stiffness > 0 && std::isfinite(t.stiffness)))
      throw std::invalid_argument("attachments." + at.name + ".tendon: stiffness " +
                                  std::to_string(t.stiffness) + " N/m: accepted > 0");
    if (!t.anchor.allFinite())
      throw std::invalid_argument("attachments." + at.name + ".tendon: the anchor is not finite");
    Eigen::Vector3d end = Eigen::Vector3d::Zero();
    for (int n : at.nodes) end += d.mesh.rest.col(n) / static_cast<double>(at.nodes.size());
    if (!((end - t.anchor).norm() > 1e-9))
      throw std::invalid_argument("attachments." + at.name +
                                  ".tendon: the anchor lies on the attachment's centroid: a "
                                  "tendon needs a length");
  }
}

void validate_muscle_definition(const MuscleDefinition& d) {
  const std::string& m = d.name;
  validate_mesh(d.mesh, m);
  if (d.regions.empty()) throw std::invalid_argument(m + ": no material region");
  if (d.region_of_tet.size() != d.mesh.tets.size())
    throw std::invalid_argument(m + ": " + std::to_string(d.region_of_tet.size()) +
                                " region indices for " + std::to_string(d.mesh.tets.size()) +
                                " tetrahedra");
  for (size_t e = 0; e < d.region_of_tet.size(); ++e)
    if (d.region_of_tet[e] < 0 || d.region_of_tet[e] >= static_cast<int>(d.regions.size()))
      throw std::invalid_argument(m + ": tetrahedron " + std::to_string(e) + " has region " +
                                  std::to_string(d.region_of_tet[e]) + " of " +
                                  std::to_string(d.regions.size()));
  for (const MaterialRegion& r : d.regions) validate_material(r.material, "materials." + r.name);
  validate_one_piece(d.mesh, m);
  validate_attachments(d);
  if (d.fibers.lines.empty()) throw std::invalid_argument(m + ": no fiber");
  for (size_t f = 0; f < d.fibers.lines.size(); ++f)
    if (d.fibers.lines[f].size() < 2)
      throw std::invalid_argument(m + ": fiber " + std::to_string(f) + " has fewer than 2 points");
  if (!d.fibers.force_share.empty()) {
    if (d.fibers.force_share.size() != d.fibers.lines.size())
      throw std::invalid_argument(m + ": " + std::to_string(d.fibers.force_share.size()) +
                                  " force shares for " + std::to_string(d.fibers.lines.size()) +
                                  " fibers");
    double sum = 0;
    for (size_t f = 0; f < d.fibers.force_share.size(); ++f) {
      if (!(d.fibers.force_share[f] > 0))
        throw std::invalid_argument(m + ": fiber " + std::to_string(f) + " has a force share <= 0");
      sum += d.fibers.force_share[f];
    }
    if (std::abs(sum - 1) > 1e-9)
      throw std::invalid_argument(m + ": the fibers' force shares sum to " + std::to_string(sum) +
                                  ", not 1");
  }
  if (!(std::abs(d.line_of_action.norm() - 1) < 1e-9))
    throw std::invalid_argument(m + ": the line of action must be a unit vector");
}

}  // namespace myofem
