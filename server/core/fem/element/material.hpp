#pragma once
// The elastic material of one mesh region: its moduli, density and model.

#include <string>

namespace myofem {

/// How a region's tissue resists deformation.
enum class MaterialModel {
  /// Linear isotropic in each element's rotated frame (the paper's): volumetric and deviatoric
  /// strain both per element, so linear tets lock as nu approaches 0.5.
  kCorotational,
  /// Nearly incompressible: the corotational law's deviatoric part per element and the
  /// volumetric part per node, on the volume of each node's patch of elements (average nodal
  /// pressure, Bonet & Burton 1998), which linear tets can keep without locking.
  kNearlyIncompressible,
};

/// The model's config name: "corotational", "nearly_incompressible".
std::string to_string(MaterialModel model);
/// Inverse of to_string. @throws std::invalid_argument listing the accepted names.
MaterialModel material_model_from_string(const std::string& name);

/// Isotropic elastic tissue.
struct Material {
  double youngs_modulus = 1.0e6;  ///< E (Pa)
  double poisson_ratio = 0.45;    ///< nu (unitless), 0 <= nu < 0.5
  double density = 1060.0;        ///< rho (kg/m^3)
  MaterialModel model = MaterialModel::kCorotational;
};

/// Lamé parameters (Pa) of a material.
struct LameParameters {
  double lambda;  ///< first Lamé parameter (Pa)
  double mu;      ///< shear modulus (Pa)
};

/// Checks E > 0, 0 <= nu < 0.5 and rho > 0 (all finite).
/// @throws std::invalid_argument naming `name`'s field and its accepted range.
void validate_material(const Material& m, const std::string& name);

/// lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)).
/// @pre validate_material(m) passes.
LameParameters lame_parameters(const Material& m);

/// The Lamé parameters of the element's own law: lame_parameters(m) for the corotational model;
/// for the nearly incompressible one its deviatoric part alone, lambda = -2 mu / 3 (so that
/// sigma = 2 mu dev(eps)), the volumetric part being the nodes'.
LameParameters element_lame_parameters(const Material& m);

/// Bulk modulus kappa = E / (3 (1 - 2 nu)) (Pa). @pre validate_material(m) passes.
double bulk_modulus(const Material& m);

}  // namespace myofem
