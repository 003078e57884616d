#include "sim/paper_muscle.hpp"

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

}  // namespace myofem
