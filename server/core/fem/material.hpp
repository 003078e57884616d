#pragma once
// Linear isotropic elastic material of one mesh region.

#include <string>

namespace myofem {

/// Linear isotropic, elastic tissue.
struct Material {
  double youngs_modulus = 1.0e6;  ///< E (Pa)
  double poisson_ratio = 0.45;    ///< nu (unitless), 0 <= nu < 0.5
  double density = 1060.0;        ///< rho (kg/m^3)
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

}  // namespace myofem
