#pragma once
// The paper's isometric set-up (Berranen et al. 2014; docs/physics.md): the fusiform muscle with
// its tendons, both tendon ends fixed, muscle E = 1 MPa, tendon E = 400 MPa, nu = 0.45, rho = 1060
// kg/m^3, alpha = beta = 0.1, gravity on.

#include <memory>
#include <vector>

#include "fem/model/fem_model.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "sim/muscle_definition.hpp"

namespace myofem {

/// Materials of the paper's muscle. The paper gives none; these are the project's defaults:
/// passive muscle E ~ 1 MPa is within the 0.1-1 MPa range of in-vivo elastography, tendon
/// E ~ 400 MPa below the ~1.2 GPa of tendon fascicles (Maganaris & Paul 1999) to keep the
/// system's stiffness contrast moderate; nu = 0.45 quasi-incompressible; soft tissue 1060 kg/m^3.
RegionMaterials paper_materials();

/// The fusiform muscle and its FEM model, both tendon ends fixed.
struct PaperMuscle {
  FusiformMuscle muscle;
  std::vector<int> proximal_end;  ///< nodes of the first section (z = 0), fixed
  std::vector<int> distal_end;    ///< nodes of the last section, fixed
  std::unique_ptr<FemModel> model;
};

/// Sets `external` (3 x nodes, N) to 61 equal pulls, totalling `force` (N), between each section
/// point of the belly's two junction sections along the line joining them at positions `x`:
/// the fibers' load on the mesh without force-length or force-velocity scaling (used by
/// `myofemd contract`, the step benchmark and FEM tests).
void set_junction_pulls(const PaperMuscle& p, const Eigen::Matrix3Xd& x, double force,
                        Eigen::Matrix3Xd* external);

/// Builds the set-up on the paper's mesh refined `refine` times (1 = the paper's 7128 tets).
PaperMuscle make_paper_muscle(int refine = 1, const FemOptions& options = {},
                              const RegionMaterials& materials = paper_materials());

/// The paper's 61 fibers (refined: more): one per section point through the belly's sections
/// (rest positions, m), from the proximal junction to the distal one.
std::vector<std::vector<Eigen::Vector3d>> paper_fibers(const FusiformMuscle& m);

/// The paper's muscle as a definition: regions "muscle" and "tendon" with `materials`, origin
/// the first section, insertion the last, the generator's fibers with equal shares, line of
/// action +z (exactly: the generator's axis). What config/paper.yaml describes.
MuscleDefinition make_paper_definition(int refine = 1,
                                       const RegionMaterials& materials = paper_materials());

}  // namespace myofem
