#include "fem/element/material.hpp"

#include <gtest/gtest.h>

namespace myofem {
namespace {

TEST(Material, LameParametersOfKnownValues) {
  // E = 1 MPa, nu = 0.25: lambda = mu = 0.4 MPa.
  const LameParameters l = lame_parameters({.youngs_modulus = 1e6, .poisson_ratio = 0.25});
  EXPECT_NEAR(l.lambda, 0.4e6, 1e-6);
  EXPECT_NEAR(l.mu, 0.4e6, 1e-6);
}

TEST(Material, RejectsPoissonRatioOutsideZeroToHalf) {
  for (double nu : {-0.1, 0.5, 0.7}) {
    try {
      validate_material({.poisson_ratio = nu}, "material.muscle");
      FAIL() << "nu = " << nu << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("material.muscle.poisson_ratio"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("0 <= nu < 0.5"), std::string::npos);
    }
  }
  EXPECT_NO_THROW(validate_material({.poisson_ratio = 0.0}, "m"));
  EXPECT_NO_THROW(validate_material({.poisson_ratio = 0.499}, "m"));
}

TEST(Material, RejectsNonPositiveModulusAndDensity) {
  EXPECT_THROW(validate_material({.youngs_modulus = 0}, "m"), std::invalid_argument);
  EXPECT_THROW(validate_material({.density = -1}, "m"), std::invalid_argument);
}

TEST(Material, ModelNamesRoundTripAndAnUnknownOneIsRefusedWithTheAcceptedNames) {
  for (MaterialModel m : {MaterialModel::kCorotational, MaterialModel::kNearlyIncompressible})
    EXPECT_EQ(material_model_from_string(to_string(m)), m);
  EXPECT_EQ(to_string(MaterialModel::kNearlyIncompressible), "nearly_incompressible");
  try {
    material_model_from_string("rubber");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("corotational, nearly_incompressible"), std::string::npos);
  }
}

}  // namespace
}  // namespace myofem
