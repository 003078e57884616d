#include "fem/element/material.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace myofem {

std::string to_string(MaterialModel model) {
  return model == MaterialModel::kCorotational ? "corotational" : "nearly_incompressible";
}

MaterialModel material_model_from_string(const std::string& name) {
  for (MaterialModel m : {MaterialModel::kCorotational, MaterialModel::kNearlyIncompressible})
    if (to_string(m) == name) return m;
  throw std::invalid_argument("unknown material model '" + name +
                              "': accepted are corotational, nearly_incompressible");
}

void validate_material(const Material& m, const std::string& name) {
  auto fail = [&](const char* field, double v, const char* range) {
    std::ostringstream s;
    s << name << "." << field << " = " << v << ": accepted range is " << range;
    throw std::invalid_argument(s.str());
  };
  if (!(std::isfinite(m.youngs_modulus) && m.youngs_modulus > 0))
    fail("youngs_modulus", m.youngs_modulus, "E > 0 Pa");
  if (!(std::isfinite(m.poisson_ratio) && m.poisson_ratio >= 0 && m.poisson_ratio < 0.5))
    fail("poisson_ratio", m.poisson_ratio, "0 <= nu < 0.5");
  if (!(std::isfinite(m.density) && m.density > 0)) fail("density", m.density, "rho > 0 kg/m^3");
}

LameParameters lame_parameters(const Material& m) {
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  return {E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))};
}

LameParameters element_lame_parameters(const Material& m) {
  const LameParameters full = lame_parameters(m);
  if (m.model == MaterialModel::kCorotational) return full;
  return {-2.0 * full.mu / 3.0, full.mu};
}

double bulk_modulus(const Material& m) {
  return m.youngs_modulus / (3.0 * (1.0 - 2.0 * m.poisson_ratio));
}

}  // namespace myofem
