#include "sim/paper_muscle.hpp"

#include "mesh/labelled_mesh.hpp"

namespace myofem {

RegionMaterials paper_materials() {
  return {
      .muscle = {.youngs_modulus = 1.0e6, .poisson_ratio = 0.45, .density = 1060.0},
      .tendon = {.youngs_modulus = 400.0e6, .poisson_ratio = 0.45, .density = 1060.0},
  };
}

void set_junction_pulls(const PaperMuscle& p, const Eigen::Matrix3Xd& x, double force,
                        Eigen::Matrix3Xd* external) {
  const FusiformMuscle& m = p.muscle;
  external->setZero();
  const double each = force / m.points_per_section;
  for (int i = 0; i < m.points_per_section; ++i) {
    const int a = m.node(m.first_belly_section, i), b = m.node(m.last_belly_section, i);
    const Eigen::Vector3d dir = (x.col(b) - x.col(a)).normalized();
    external->col(a) += each * dir;
    external->col(b) -= each * dir;
  }
}

PaperMuscle make_paper_muscle(int refine, const FemOptions& options,
                              const RegionMaterials& materials) {
  PaperMuscle p;
  p.muscle = make_fusiform_muscle(FusiformParams{}.refined(refine));
  p.proximal_end = p.muscle.section_nodes(0);
  p.distal_end = p.muscle.section_nodes(p.muscle.section_count - 1);
  std::vector<int> fixed = p.proximal_end;
  fixed.insert(fixed.end(), p.distal_end.begin(), p.distal_end.end());
  p.model = std::make_unique<FemModel>(p.muscle.mesh, materials, fixed, options);
  return p;
}

std::vector<std::vector<Eigen::Vector3d>> paper_fibers(const FusiformMuscle& m) {
  std::vector<std::vector<Eigen::Vector3d>> fibers(m.points_per_section);
  for (int p = 0; p < m.points_per_section; ++p)
    for (int s = m.first_belly_section; s <= m.last_belly_section; ++s)
      fibers[p].push_back(m.mesh.rest.col(m.node(s, p)));
  return fibers;
}

MuscleDefinition make_paper_definition(int refine, const RegionMaterials& materials) {
  const FusiformMuscle m = make_fusiform_muscle(FusiformParams{}.refined(refine));
  const LabelledMesh l = labelled_fusiform(m);
  MuscleDefinition d;
  d.name = "paper";
  d.mesh = l.mesh;
  d.regions = {{.name = "muscle", .material = materials.muscle, .tissue = Region::kMuscle},
               {.name = "tendon", .material = materials.tendon, .tissue = Region::kTendon}};
  d.region_of_tet = l.group_of_tet;
  d.attachments = {{.name = "origin", .nodes = l.surface_groups.at("origin")},
                   {.name = "insertion", .nodes = l.surface_groups.at("insertion")}};
  d.fibers.lines = paper_fibers(m);
  d.line_of_action = Eigen::Vector3d::UnitZ();
  return d;
}

}  // namespace myofem
