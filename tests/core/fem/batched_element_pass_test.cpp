#include "fem/assembly/batched_element_pass.hpp"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "sim/paper_muscle.hpp"
#include "support/box_mesh.hpp"

namespace myofem {
namespace {

// Reference: element by element through CorotationalElement, scattered the plain way.
void reference(const FemModel& model, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v,
               double c, Eigen::Matrix3Xd* f, Eigen::MatrixXd* K) {
  f->setZero(3, model.node_count());
  K->setZero(3 * model.node_count(), 3 * model.node_count());
  for (int e = 0; e < model.element_count(); ++e) {
    const Tet& t = model.mesh().tets[e];
    const CorotationalElement& el = model.elements()[e];
    Eigen::Matrix3d ds, vs;
    for (int k = 0; k < 3; ++k) {
      ds.col(k) = x.col(t[k + 1]) - x.col(t[0]);
      vs.col(k) = v.col(t[k + 1]) - v.col(t[0]);
    }
    const Eigen::Matrix3d F = el.deformation_gradient(ds);
    const Eigen::Matrix3d R = el.rotation(ds, F, model.options().rotation);
    const Eigen::Matrix<double, 3, 4> fe = el.forces(F + c * vs * el.dm_inv, R);
    const Eigen::Matrix<double, 12, 12> Ke = el.stiffness_matrix(R);
    for (int a = 0; a < 4; ++a) {
      f->col(t[a]) += fe.col(a);
      for (int b = 0; b < 4; ++b)
        K->block<3, 3>(3 * t[a], 3 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
    }
  }
}

void expect_matches_reference(const TetMesh& mesh, RotationMethod method) {
  const FemModel model(mesh, RegionMaterials{}, {}, {.rotation = method});
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  // A strained, rotated, moving state.
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3Xd x = Q * mesh.rest, v(3, mesh.node_count());
  const double size = (mesh.rest.rowwise().maxCoeff() - mesh.rest.rowwise().minCoeff()).norm();
  for (int n = 0; n < mesh.node_count(); ++n)
    for (int i = 0; i < 3; ++i) {
      x(i, n) += 2e-3 * size * noise(rng);
      v(i, n) = noise(rng);
    }
  Eigen::Matrix3Xd f_ref;
  Eigen::MatrixXd K_ref;
  reference(model, x, v, 0.01, &f_ref, &K_ref);

  BatchedElementPass pass(model);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, mesh.node_count());
  BlockSparseMatrix A = model.pattern();  // no fixed nodes: the full matrix
  EXPECT_EQ(pass.run(x, &v, 0.01, 1.0, 1.0, false, &f, A.values().data()), 0);
  EXPECT_LT((f - f_ref).norm(), 1e-10 * f_ref.norm());
  EXPECT_LT((A.to_dense() - K_ref).norm(), 1e-10 * K_ref.norm());
}

TEST(BatchedElementPass, MatchesTheScalarElementForEveryRotationMethod) {
  const TetMesh box = test::make_box_mesh(0.02, 0.01, 0.03, 1, 1, 1);  // 6 tets: a padded batch
  ASSERT_NE(box.tet_count() % 4, 0);
  for (RotationMethod m : {RotationMethod::kNone, RotationMethod::kQr, RotationMethod::kPolar}) {
    expect_matches_reference(box, m);
    expect_matches_reference(test::make_box_mesh(0.02, 0.01, 0.03, 2, 2, 3), m);
  }
}

TEST(BatchedElementPass, CountsInvertedElements) {
  const TetMesh box = test::make_box_mesh(0.01, 0.01, 0.01, 1, 1, 1);
  const FemModel model(box, RegionMaterials{}, {}, {});
  Eigen::Matrix3Xd x = box.rest;
  x.row(2) *= -1.0;  // mirror: every tet inverted
  BatchedElementPass pass(model);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, box.node_count());
  EXPECT_EQ(pass.run(x, nullptr, 0.0, 1.0, 0.0, false, &f, nullptr), box.tet_count());
}

}  // namespace
}  // namespace myofem
