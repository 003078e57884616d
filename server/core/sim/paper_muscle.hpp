#pragma once
// The paper's isometric set-up (PAPER.md): the fusiform muscle with its tendons, both tendon
// ends fixed, muscle E = 1 MPa, tendon E = 400 MPa, nu = 0.45, rho = 1060 kg/m^3,
// alpha = beta = 0.1, gravity on.

#include <memory>
#include <vector>

#include "fem/fem_model.hpp"
#include "mesh/fusiform_muscle.hpp"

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

/// Builds the set-up on the paper's mesh refined `refine` times (1 = the paper's 7128 tets).
PaperMuscle make_paper_muscle(int refine = 1, const FemOptions& options = {},
                              const RegionMaterials& materials = paper_materials());

}  // namespace myofem
