#include "fem/element/corotational_element.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "fem/assembly/element_assembly.hpp"
#include "sim/paper_muscle.hpp"
#include "support/box_mesh.hpp"

namespace myofem {
namespace {

const Material kTissue{.youngs_modulus = 1e6, .poisson_ratio = 0.45, .density = 1060};

Eigen::Matrix<double, 3, 4> skewed_tet() {
  Eigen::Matrix<double, 3, 4> x;
  x << 0.0, 0.011, 0.002, 0.001,  //
      0.0, 0.001, 0.009, 0.002,   //
      0.0, 0.0015, 0.001, 0.012;
  return x;
}

// Largest elastic force (N) over all nodes of the paper muscle at positions x.
double max_force(const FemModel& model, const Eigen::Matrix3Xd& x) {
  ElementAssembly a(model);
  a.run(x, nullptr, {});
  return a.forces().colwise().norm().maxCoeff();
}

FemModel paper_model(RotationMethod method) {
  PaperMuscle p = make_paper_muscle(1, {.rotation = method});
  return FemModel(p.muscle.mesh, paper_materials(), {}, {.rotation = method});
}

// Reference force scale: the same mesh stretched by 1% along its axis.
double one_percent_stretch_force(const FemModel& model) {
  Eigen::Matrix3Xd x = model.mesh().rest;
  x.row(2) *= 1.01;
  return max_force(model, x);
}

TEST(CorotationalElement, RigidTranslationGivesZeroForce) {
  for (RotationMethod m : {RotationMethod::kNone, RotationMethod::kQr, RotationMethod::kPolar}) {
    const FemModel model = paper_model(m);
    Eigen::Matrix3Xd x = model.mesh().rest;
    x.colwise() += Eigen::Vector3d(0.3, -1.2, 0.7);
    EXPECT_LT(max_force(model, x), 1e-9 * one_percent_stretch_force(model));
  }
}

TEST(CorotationalElement, RigidRotationGivesZeroForce) {
  const std::vector<Eigen::Matrix3d> rotations = {
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix()};
  for (RotationMethod m : {RotationMethod::kQr, RotationMethod::kPolar}) {
    const FemModel model = paper_model(m);
    const double scale = one_percent_stretch_force(model);
    for (const auto& Q : rotations) {
      const Eigen::Matrix3Xd x = (Q * model.mesh().rest).colwise() + Eigen::Vector3d(0.1, 0, 0.2);
      EXPECT_LT(max_force(model, x), 1e-9 * scale);
    }
  }
}

TEST(CorotationalElement, LinearElementIsNotRotationInvariant) {
  const FemModel model = paper_model(RotationMethod::kNone);
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // A 90 degree turn looks like a huge strain to the linear element: far above a 1% stretch.
  EXPECT_GT(max_force(model, Q * model.mesh().rest), 10 * one_percent_stretch_force(model));
}

TEST(CorotationalElement, StiffnessIsSymmetricPsdWithSixZeroModes) {
  const auto e = CorotationalElement::make(skewed_tet(), lame_parameters(kTissue));
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  for (const Eigen::Matrix3d& rot : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), R}) {
    const Eigen::Matrix<double, 12, 12> K = e.stiffness_matrix(rot);
    EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(K);
    const auto ev = eig.eigenvalues();
    const double top = ev.maxCoeff();
    int zeros = 0;
    for (int i = 0; i < 12; ++i) {
      EXPECT_GT(ev[i], -1e-10 * top);
      zeros += std::abs(ev[i]) < 1e-10 * top;
    }
    EXPECT_EQ(zeros, 6);
    // Smallest non-zero mode is well separated from the zero ones.
    EXPECT_GT(ev[6], 1e-4 * top);
  }
}

TEST(CorotationalElement, LinearStiffnessIsMinusForceDerivative) {
  const auto e = CorotationalElement::make(skewed_tet(), lame_parameters(kTissue));
  const Eigen::Matrix<double, 12, 12> K = e.stiffness_matrix(Eigen::Matrix3d::Identity());
  const Eigen::Matrix<double, 3, 4> X = skewed_tet();
  auto force = [&](const Eigen::Matrix<double, 3, 4>& x) {
    Eigen::Matrix3d ds;
    for (int k = 0; k < 3; ++k) ds.col(k) = x.col(k + 1) - x.col(0);
    return e.forces(e.deformation_gradient(ds), Eigen::Matrix3d::Identity());
  };
  const double d = 1e-7;
  for (int j = 0; j < 12; ++j) {
    Eigen::Matrix<double, 3, 4> xp = X, xm = X;
    xp(j % 3, j / 3) += d;
    xm(j % 3, j / 3) -= d;
    const Eigen::Matrix<double, 3, 4> df = (force(xp) - force(xm)) / (2 * d);
    for (int i = 0; i < 12; ++i) EXPECT_NEAR(-df(i % 3, i / 3), K(i, j), 1e-6 * K.norm());
  }
}

TEST(CorotationalElement, PolarForceIsMinusEnergyGradient) {
  // With the polar rotation the corotational force is exactly -dW/dx of
  // W = 1/2 (R^T x - x0)^T K0 (R^T x - x0), even at large rotation.
  const auto e = CorotationalElement::make(skewed_tet(), lame_parameters(kTissue));
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 0, 1).normalized()).toRotationMatrix();
  Eigen::Matrix<double, 3, 4> x = Q * skewed_tet();
  x(0, 2) += 0.0008;
  x(2, 3) -= 0.0005;
  auto edges = [](const Eigen::Matrix<double, 3, 4>& p) {
    Eigen::Matrix3d ds;
    for (int k = 0; k < 3; ++k) ds.col(k) = p.col(k + 1) - p.col(0);
    return ds;
  };
  auto energy = [&](const Eigen::Matrix<double, 3, 4>& p) {
    const Eigen::Matrix3d F = e.deformation_gradient(edges(p));
    const Eigen::Matrix3d H = polar_rotation(F).transpose() * F - Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d eps = 0.5 * (H + H.transpose());
    return e.volume * (e.mu * eps.squaredNorm() + 0.5 * e.lambda * eps.trace() * eps.trace());
  };
  const Eigen::Matrix3d F = e.deformation_gradient(edges(x));
  const Eigen::Matrix<double, 3, 4> f = e.forces(F, polar_rotation(F));
  const double d = 1e-8;
  for (int j = 0; j < 12; ++j) {
    Eigen::Matrix<double, 3, 4> xp = x, xm = x;
    xp(j % 3, j / 3) += d;
    xm(j % 3, j / 3) -= d;
    const double grad = (energy(xp) - energy(xm)) / (2 * d);
    EXPECT_NEAR(f(j % 3, j / 3), -grad, 1e-5 * f.norm()) << "dof " << j;
  }
}

TEST(CorotationalElement, PatchTestAffineDisplacementGivesUniformStrainAndNoInteriorForce) {
  const TetMesh mesh = test::make_box_mesh(0.03, 0.02, 0.04, 3, 2, 4);
  Eigen::Matrix3d A;
  A << 1.01, 0.002, -0.003,  //
      0.001, 0.995, 0.002,   //
      0.0, 0.004, 1.02;
  const Eigen::Vector3d b(0.001, -0.002, 0.003);
  const Eigen::Matrix3Xd x = (A * mesh.rest).colwise() + b;
  // The QR ("large") frame depends on each element's edge directions, so under a non-rotational
  // affine map it differs between elements and the patch test holds only to second order in the
  // strain; the linear and polar elements pass it exactly.
  for (RotationMethod m : {RotationMethod::kNone, RotationMethod::kPolar}) {
    const FemModel model(mesh, {.muscle = kTissue}, {}, {.rotation = m});
    // Every element sees F = A.
    for (int e = 0; e < model.element_count(); ++e) {
      const Tet& t = mesh.tets[e];
      Eigen::Matrix3d ds;
      for (int k = 0; k < 3; ++k) ds.col(k) = x.col(t[k + 1]) - x.col(t[0]);
      ASSERT_TRUE(model.elements()[e].deformation_gradient(ds).isApprox(A, 1e-12));
    }
    ElementAssembly a(model);
    a.run(x, nullptr, {});
    const double scale = a.forces().colwise().norm().maxCoeff();
    ASSERT_GT(scale, 0);
    for (int n = 0; n < mesh.node_count(); ++n) {
      const Eigen::Vector3d p = mesh.rest.col(n);
      const bool interior = p.x() > 1e-9 && p.x() < 0.03 - 1e-9 && p.y() > 1e-9 &&
                            p.y() < 0.02 - 1e-9 && p.z() > 1e-9 && p.z() < 0.04 - 1e-9;
      if (interior) {
        EXPECT_LT(a.forces().col(n).norm(), 1e-10 * scale) << "node " << n;
      }
    }
  }
}

}  // namespace
}  // namespace myofem
