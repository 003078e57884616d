#include "fem/element/element_rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace myofem {
namespace {

TEST(ElementRotation, PolarRecoversTheRotationOfRotatedStretch) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  Eigen::Matrix3d S;
  S << 1.2, 0.1, 0.0, 0.1, 0.9, 0.05, 0.0, 0.05, 1.05;  // symmetric positive definite
  EXPECT_TRUE(polar_rotation(R * S).isApprox(R, 1e-12));
}

TEST(ElementRotation, PolarOfAnInvertedGradientIsAProperRotation) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(2, 2) = -0.5;
  const Eigen::Matrix3d R = polar_rotation(F);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(ElementRotation, EdgeFrameIsRightHandedOrthonormal) {
  const Eigen::Matrix3d f = edge_frame({0.3, -0.1, 0.2}, {0.05, 0.4, 0.1});
  EXPECT_TRUE((f.transpose() * f).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(f.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(f.col(0).isApprox(Eigen::Vector3d(0.3, -0.1, 0.2).normalized(), 1e-12));
}

}  // namespace
}  // namespace myofem
