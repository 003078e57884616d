#include "mesh/labelled_mesh.hpp"

#include "mesh/fusiform_muscle.hpp"

namespace myofem {

LabelledMesh labelled_fusiform(const FusiformMuscle& m) {
  LabelledMesh l;
  l.mesh = m.mesh;
  l.volume_groups = {"muscle", "tendon"};
  l.group_of_tet.reserve(m.mesh.region.size());
  for (Region r : m.mesh.region) l.group_of_tet.push_back(r == Region::kTendon ? 1 : 0);
  l.surface_groups["origin"] = m.section_nodes(0);
  l.surface_groups["insertion"] = m.section_nodes(m.section_count - 1);
  return l;
}

}  // namespace myofem
